//! Reading Mechanical Turk batch results back (paper section 3): "Before a user can work on the
//! HITs, he/she needs to pass a 'qualification' test by correctly answering at least four of five
//! images. For each HIT, we have four control images and the user must correctly answer three of
//! them for us to accept the data."
//!
//! Input: MTurk's batch results CSV (one row per assignment) with `WorkerId`, `AssignmentId`,
//! `Input.hit_id` and the answers in `Answer.q01` ... (or all of them as JSON in
//! `Answer.taskAnswers`, as crowd-form layouts write them). Several files may be given (the
//! qualification's results and the HITs'); an assignment seen twice must be identical.
//!
//! Rules, in order:
//! 1. A worker's qualification score is their first qualification assignment's count of right
//!    answers (no retakes until a pass). Workers without one are not qualified, unless the
//!    qualification was MTurk's own auto-graded test (`qualified_by_mturk`).
//! 2. A HIT assignment is kept when its worker is qualified and it has at least the required
//!    number of controls right; a blank control counts as wrong.
//! 3. The kept assignments' answers on pair images become comparisons: A means the vertex marked A
//!    is more salient (`a` = A), B the opposite (`a` = B), same is `same`. Blank answers are
//!    skipped and counted.
//!
//! The report gives the rejection rate (rejected HIT assignments over all HIT assignments; the
//! paper rejected 8.6%), and per worker their qualification score, HITs kept, control accuracy and
//! agreement: the share of their pair answers that match the majority of the other workers' kept
//! answers on the same image (items with no other answer, or a tie, are left out).

use crate::csv::Table;
use crate::manifest::{Answer, Manifest, QUALIFICATION_ID, Role};
use rankings::Relation;
use serde::Serialize;
use std::collections::{BTreeMap, HashMap};

/// Settings for [`ingest`]; `None` takes the manifest's value.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct IngestOptions {
    pub min_qualification_right: Option<usize>,
    pub min_controls_right: Option<usize>,
    /// The qualification was MTurk's auto-graded test: every worker in the results passed it.
    pub qualified_by_mturk: bool,
}

/// A results file: its name (for messages) and its table.
#[derive(Clone, Debug)]
pub struct ResultsFile {
    pub name: String,
    pub table: Table,
}

/// Why results cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum IngestError {
    #[error("{file}: no `{column}` column: is this an MTurk batch results file?")]
    MissingColumn { file: String, column: String },
    #[error(
        "{file}: row {row}: hit_id `{hit}` is not one of these HITs: was it made into another folder (--hits)?"
    )]
    UnknownHit {
        file: String,
        row: usize,
        hit: String,
    },
    #[error("{file}: row {row}: the {column} is empty")]
    Empty {
        file: String,
        row: usize,
        column: String,
    },
    #[error("{file}: row {row}: assignment {assignment} appears twice with different answers")]
    Conflict {
        file: String,
        row: usize,
        assignment: String,
    },
    #[error("{file}: row {row}: Answer.taskAnswers is not a JSON list of answers: {message}")]
    TaskAnswers {
        file: String,
        row: usize,
        message: String,
    },
    #[error(
        "no qualification answers in the results: pass the qualification's results file too, or --qualified-by-mturk if MTurk's own qualification test (mturk/qualification-test.xml) screened the workers"
    )]
    NoQualification,
    #[error("the results hold no HIT assignments, only the qualification")]
    NoHits,
    #[error(
        "--{flag} {need}: the HITs were made with {of} {what}, so no one could pass; give at most {of}"
    )]
    Threshold {
        flag: &'static str,
        need: usize,
        of: usize,
        what: &'static str,
    },
}

/// One kept answer: `a` is the more salient vertex of a `more` relation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct KeptAnswer {
    pub mesh: usize,
    pub a: u32,
    pub b: u32,
    pub relation: Relation,
    pub worker: String,
    /// The image it answers.
    pub image: usize,
}

/// What happened to one worker.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorkerReport {
    pub worker: String,
    /// (right, asked) of their qualification, if they took it.
    pub qualification: Option<(usize, usize)>,
    pub qualified: bool,
    pub hits_submitted: usize,
    pub hits_kept: usize,
    pub controls_right: usize,
    pub controls_asked: usize,
    /// Share of answers agreeing with the other workers' majority, and how many were compared.
    pub agreement: Option<f64>,
    pub agreement_items: usize,
}

/// A rejected HIT assignment and why.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Rejection {
    pub assignment: String,
    pub worker: String,
    pub hit: String,
    pub reason: String,
}

/// The ingestion report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub hit_assignments: usize,
    pub rejected: usize,
    pub rejected_unqualified: usize,
    pub rejected_controls: usize,
    /// Rejected HIT assignments over all HIT assignments.
    pub rejection_rate: f64,
    pub qualification_takers: usize,
    pub qualification_passed: usize,
    pub kept_answers: usize,
    pub blank_answers: usize,
    /// Mean of the workers' agreement, weighted by items compared.
    pub agreement: Option<f64>,
    pub workers: Vec<WorkerReport>,
    pub rejections: Vec<Rejection>,
    pub min_qualification_right: usize,
    pub min_controls_right: usize,
    pub qualified_by_mturk: bool,
}

/// One assignment as read.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Assignment {
    id: String,
    worker: String,
    hit: usize, // index into manifest.hits, or usize::MAX for the qualification
    answers: Vec<Option<Answer>>,
}

const QUAL: usize = usize::MAX;

fn read_assignments(m: &Manifest, files: &[ResultsFile]) -> Result<Vec<Assignment>, IngestError> {
    let hit_index: HashMap<&str, usize> = m
        .hits
        .iter()
        .enumerate()
        .map(|(i, h)| (h.id.as_str(), i))
        .chain([(QUALIFICATION_ID, QUAL)])
        .collect();
    let mut out: Vec<Assignment> = Vec::new();
    let mut seen: HashMap<String, usize> = HashMap::new();
    for f in files {
        let col = |name: &str| {
            f.table
                .column(name)
                .ok_or_else(|| IngestError::MissingColumn {
                    file: f.name.clone(),
                    column: name.to_string(),
                })
        };
        let (worker_c, assign_c, hit_c) =
            (col("WorkerId")?, col("AssignmentId")?, col("Input.hit_id")?);
        let task_c = f.table.column("Answer.taskAnswers");
        let width = m.settings.per_hit.max(m.settings.qualification_items);
        let slot_c: Vec<Option<usize>> = (1..=width)
            .map(|s| {
                f.table
                    .column(&format!("Answer.{}", crate::mturk::field(s)))
            })
            .collect();
        for (row, fields) in &f.table.rows {
            let get = |c: usize| fields[c].trim().to_string();
            let empty = |what: &str| IngestError::Empty {
                file: f.name.clone(),
                row: *row,
                column: what.to_string(),
            };
            let worker = get(worker_c);
            let id = get(assign_c);
            let hit_id = get(hit_c);
            if worker.is_empty() {
                return Err(empty("WorkerId"));
            }
            if id.is_empty() {
                return Err(empty("AssignmentId"));
            }
            let hit = *hit_index
                .get(hit_id.as_str())
                .ok_or_else(|| IngestError::UnknownHit {
                    file: f.name.clone(),
                    row: *row,
                    hit: hit_id.clone(),
                })?;
            let mut answers: Vec<Option<Answer>> = slot_c
                .iter()
                .map(|c| c.and_then(|c| Answer::parse(&fields[c])))
                .collect();
            if let Some(c) = task_c
                && !fields[c].trim().is_empty()
            {
                let from_json = task_answers(&fields[c], width).map_err(|message| {
                    IngestError::TaskAnswers {
                        file: f.name.clone(),
                        row: *row,
                        message,
                    }
                })?;
                for (slot, a) in from_json.into_iter().enumerate() {
                    if answers[slot].is_none() {
                        answers[slot] = a;
                    }
                }
            }
            let a = Assignment {
                id: id.clone(),
                worker,
                hit,
                answers,
            };
            match seen.get(&id) {
                Some(&k) if out[k] == a => continue,
                Some(_) => {
                    return Err(IngestError::Conflict {
                        file: f.name.clone(),
                        row: *row,
                        assignment: id,
                    });
                }
                None => {
                    seen.insert(id, out.len());
                    out.push(a);
                }
            }
        }
    }
    Ok(out)
}

/// Answers from crowd-form's `taskAnswers` JSON: a list with one object of `qNN` fields (values
/// `A`/`B`/`same`, or `{"on": true}` objects keyed `qNN.A` when radio buttons are crowd elements).
fn task_answers(text: &str, width: usize) -> Result<Vec<Option<Answer>>, String> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let obj = match &v {
        serde_json::Value::Array(a) => a.first().cloned().unwrap_or_default(),
        o @ serde_json::Value::Object(_) => o.clone(),
        _ => return Err("expected a list".into()),
    };
    let mut out = vec![None; width];
    for (slot, o) in out.iter_mut().enumerate() {
        let f = crate::mturk::field(slot + 1);
        if let Some(s) = obj.get(&f).and_then(|x| x.as_str()) {
            *o = Answer::parse(s);
            continue;
        }
        for (suffix, ans) in [("A", Answer::A), ("B", Answer::B), ("same", Answer::Same)] {
            let on = obj
                .get(format!("{f}.{suffix}"))
                .and_then(|x| x.get("on"))
                .and_then(|x| x.as_bool());
            if on == Some(true) {
                *o = Some(ans);
            }
        }
    }
    Ok(out)
}

/// Applies the rules of the module docs.
pub fn ingest(
    m: &Manifest,
    files: &[ResultsFile],
    o: &IngestOptions,
) -> Result<(Vec<KeptAnswer>, Report), IngestError> {
    let min_q = o
        .min_qualification_right
        .unwrap_or(m.settings.min_qualification_right);
    let min_c = o
        .min_controls_right
        .unwrap_or(m.settings.min_controls_right);
    // A threshold above what was made rejects every worker or HIT: refused, not applied.
    if min_q > m.settings.qualification_items {
        return Err(IngestError::Threshold {
            flag: "min-qualification",
            need: min_q,
            of: m.settings.qualification_items,
            what: "qualification items",
        });
    }
    if min_c > m.settings.controls {
        return Err(IngestError::Threshold {
            flag: "min-controls",
            need: min_c,
            of: m.settings.controls,
            what: "controls per HIT",
        });
    }
    let all = read_assignments(m, files)?;

    // 1. Qualification.
    let mut qual: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for a in all.iter().filter(|a| a.hit == QUAL) {
        if qual.contains_key(&a.worker) {
            continue;
        }
        let items = &m.qualification.items;
        let right = items
            .iter()
            .enumerate()
            .filter(|&(s, &i)| a.answers.get(s).copied().flatten() == m.images[i].answer)
            .count();
        qual.insert(a.worker.clone(), (right, items.len()));
    }
    if qual.is_empty() && !o.qualified_by_mturk {
        return Err(IngestError::NoQualification);
    }
    let qualified = |w: &str| o.qualified_by_mturk || qual.get(w).is_some_and(|&(r, _)| r >= min_q);

    // 2. HIT assignments.
    let hits: Vec<&Assignment> = all.iter().filter(|a| a.hit != QUAL).collect();
    if hits.is_empty() {
        return Err(IngestError::NoHits);
    }
    let mut workers: BTreeMap<String, WorkerReport> = BTreeMap::new();
    let mut rejections = Vec::new();
    let (mut unq, mut ctl) = (0, 0);
    let mut kept_assignments = Vec::new();
    for a in &hits {
        let h = &m.hits[a.hit];
        let w = workers
            .entry(a.worker.clone())
            .or_insert_with(|| WorkerReport {
                worker: a.worker.clone(),
                qualification: qual.get(&a.worker).copied(),
                qualified: qualified(&a.worker),
                hits_submitted: 0,
                hits_kept: 0,
                controls_right: 0,
                controls_asked: 0,
                agreement: None,
                agreement_items: 0,
            });
        w.hits_submitted += 1;
        let controls: Vec<(usize, usize)> = h
            .items
            .iter()
            .enumerate()
            .filter(|&(_, &i)| m.images[i].role == Role::Control)
            .map(|(s, &i)| (s, i))
            .collect();
        let right = controls
            .iter()
            .filter(|&&(s, i)| a.answers.get(s).copied().flatten() == m.images[i].answer)
            .count();
        w.controls_right += right;
        w.controls_asked += controls.len();
        let reason = if !qualified(&a.worker) {
            unq += 1;
            Some(match qual.get(&a.worker) {
                None => "the worker did not take the qualification".to_string(),
                Some(&(r, n)) => format!("qualification {r} of {n} right (needs {min_q})"),
            })
        } else if right < min_c {
            ctl += 1;
            Some(format!(
                "controls {right} of {} right (needs {min_c})",
                controls.len()
            ))
        } else {
            None
        };
        match reason {
            Some(reason) => rejections.push(Rejection {
                assignment: a.id.clone(),
                worker: a.worker.clone(),
                hit: h.id.clone(),
                reason,
            }),
            None => {
                w.hits_kept += 1;
                kept_assignments.push(*a);
            }
        }
    }

    // 3. Kept answers.
    let mut kept = Vec::new();
    let mut blank = 0;
    let mut by_image: HashMap<usize, Vec<(&str, Answer)>> = HashMap::new();
    for a in &kept_assignments {
        for (s, &i) in m.hits[a.hit].items.iter().enumerate() {
            let im = &m.images[i];
            if im.role != Role::Pair {
                continue;
            }
            let Some(ans) = a.answers.get(s).copied().flatten() else {
                blank += 1;
                continue;
            };
            by_image.entry(i).or_default().push((&a.worker, ans));
            let (va, vb, relation) = match ans {
                Answer::A => (im.a, im.b, Relation::More),
                Answer::B => (im.b, im.a, Relation::More),
                Answer::Same => (im.a, im.b, Relation::Same),
            };
            kept.push(KeptAnswer {
                mesh: im.mesh,
                a: va,
                b: vb,
                relation,
                worker: a.worker.clone(),
                image: i,
            });
        }
    }

    // Agreement with the other workers' kept answers.
    let mut agree_total = (0usize, 0usize);
    for a in &hits {
        let mut agree = 0;
        let mut n = 0;
        for (s, &i) in m.hits[a.hit].items.iter().enumerate() {
            if m.images[i].role != Role::Pair {
                continue;
            }
            let Some(ans) = a.answers.get(s).copied().flatten() else {
                continue;
            };
            let Some(others) = by_image.get(&i) else {
                continue;
            };
            let mut votes: BTreeMap<&str, usize> = BTreeMap::new();
            for &(_, x) in others.iter().filter(|(w, _)| *w != a.worker) {
                *votes.entry(x.as_str()).or_default() += 1;
            }
            let mut v: Vec<(&str, usize)> = votes.into_iter().collect();
            v.sort_by_key(|x| std::cmp::Reverse(x.1));
            match v.as_slice() {
                [] => continue,
                [first, second, ..] if first.1 == second.1 => continue,
                [first, ..] => {
                    n += 1;
                    agree += usize::from(first.0 == ans.as_str());
                }
            }
        }
        let w = workers.get_mut(&a.worker).expect("inserted above");
        let (ag, items) = (
            w.agreement.unwrap_or(0.0) * w.agreement_items as f64 + agree as f64,
            w.agreement_items + n,
        );
        w.agreement_items = items;
        w.agreement = (items > 0).then(|| ag / items as f64);
        agree_total.0 += agree;
        agree_total.1 += n;
    }
    let hit_assignments = hits.len();
    let rejected = rejections.len();
    let report = Report {
        hit_assignments,
        rejected,
        rejected_unqualified: unq,
        rejected_controls: ctl,
        rejection_rate: rejected as f64 / hit_assignments as f64,
        qualification_takers: qual.len(),
        qualification_passed: qual.values().filter(|&&(r, _)| r >= min_q).count(),
        kept_answers: kept.len(),
        blank_answers: blank,
        agreement: (agree_total.1 > 0).then(|| agree_total.0 as f64 / agree_total.1 as f64),
        workers: workers.into_values().collect(),
        rejections,
        min_qualification_right: min_q,
        min_controls_right: min_c,
        qualified_by_mturk: o.qualified_by_mturk,
    };
    Ok((kept, report))
}

impl Report {
    /// The report as Markdown.
    pub fn markdown(&self) -> String {
        let pct = |x: f64| format!("{:.1}%", 100.0 * x);
        let mut s = format!(
            "HIT assignments: {} submitted, {} rejected ({}): {} by workers who did not pass the qualification, {} with under {} controls right\n",
            self.hit_assignments,
            self.rejected,
            pct(self.rejection_rate),
            self.rejected_unqualified,
            self.rejected_controls,
            self.min_controls_right
        );
        if self.qualified_by_mturk {
            s.push_str("qualification: screened by MTurk's own test\n");
        } else {
            s.push_str(&format!(
                "qualification: {} workers took it, {} passed ({} right needed)\n",
                self.qualification_takers, self.qualification_passed, self.min_qualification_right
            ));
        }
        s.push_str(&format!(
            "kept answers: {} ({} left blank); agreement with the other workers' majority: {}\n\n",
            self.kept_answers,
            self.blank_answers,
            self.agreement.map_or("n/a".into(), pct)
        ));
        s.push_str("| worker | qualification | HITs kept | controls right | agreement (items) |\n|---|---|---|---|---|\n");
        for w in &self.workers {
            s.push_str(&format!(
                "| {} | {} | {} of {} | {} of {} | {} ({}) |\n",
                w.worker,
                w.qualification
                    .map_or("-".into(), |(r, n)| format!("{r} of {n}")),
                w.hits_kept,
                w.hits_submitted,
                w.controls_right,
                w.controls_asked,
                w.agreement.map_or("n/a".into(), pct),
                w.agreement_items
            ));
        }
        s
    }
}
