//! The Table 1 layout: per object family, the number of inequality samples and each method's
//! percent error, plus the overall row and the C chosen in each fold.

use crate::cv::CvResult;
use crate::splits::Split;
use std::collections::BTreeMap;
use std::fmt::Write;

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Row {
    pub family: String,
    pub samples: usize,
    /// Percent error per method, in the table's method order.
    pub error_percent: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Table {
    pub split: Split,
    pub methods: Vec<String>,
    pub rows: Vec<Row>,
    pub overall: Row,
    /// The C chosen in each outer fold, per method.
    pub chosen_c: BTreeMap<String, Vec<f64>>,
}

impl Table {
    /// Builds the table from results of several methods on the same split and pairs.
    pub fn from_results(results: &[CvResult]) -> Table {
        let methods: Vec<String> = results.iter().map(|r| r.method.clone()).collect();
        let families: Vec<String> = results
            .first()
            .map(|r| r.per_family.keys().cloned().collect())
            .unwrap_or_default();
        let rows = families
            .iter()
            .map(|f| Row {
                family: f.clone(),
                samples: results[0].per_family[f].total,
                error_percent: results
                    .iter()
                    .map(|r| r.per_family.get(f).map(|e| e.percent()).unwrap_or(0.0))
                    .collect(),
            })
            .collect();
        let overall = Row {
            family: "all".into(),
            samples: results.first().map(|r| r.overall.total).unwrap_or(0),
            error_percent: results.iter().map(|r| r.overall.percent()).collect(),
        };
        let chosen_c = results
            .iter()
            .map(|r| {
                (
                    r.method.clone(),
                    r.folds.iter().map(|f| f.chosen_c).collect(),
                )
            })
            .collect();
        Table {
            split: results
                .first()
                .map(|r| r.split)
                .unwrap_or(Split::Comparison),
            methods,
            rows,
            overall,
            chosen_c,
        }
    }

    /// The table as GitHub Markdown.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "Split by {}:",
            match self.split {
                Split::Comparison => "comparison",
                Split::Mesh => "mesh",
            }
        );
        let _ = writeln!(s);
        let _ = write!(s, "| object | samples |");
        for m in &self.methods {
            let _ = write!(s, " {} (% error) |", display_name(m));
        }
        let _ = writeln!(s);
        let _ = write!(s, "|---|---:|");
        for _ in &self.methods {
            let _ = write!(s, "---:|");
        }
        let _ = writeln!(s);
        for r in self.rows.iter().chain(std::iter::once(&self.overall)) {
            let name = if r.family == "all" {
                "**all**".to_string()
            } else {
                r.family.replace('_', " ")
            };
            let _ = write!(s, "| {} | {} |", name, r.samples);
            for e in &r.error_percent {
                let _ = write!(s, " {e:.1} |");
            }
            let _ = writeln!(s);
        }
        let _ = writeln!(s);
        for (m, cs) in &self.chosen_c {
            let list: Vec<String> = cs.iter().map(|c| format!("{c}")).collect();
            let _ = writeln!(
                s,
                "C chosen per fold for {}: {}",
                display_name(m),
                list.join(", ")
            );
        }
        s
    }
}

fn display_name(m: &str) -> &str {
    match m {
        "ranksvm" => "RankSVM",
        "deep" => "deep ranking",
        other => other,
    }
}
