//! `tactile eval`: how good a saliency model is (paper section 6).
//!
//! - `tactile eval RANKINGS --model M`: the pairwise error of a model on the comparisons'
//!   inequality pairs, per object family (section 6.2).
//! - `tactile eval RANKINGS --folds 5 [--methods deep,ranksvm] [--split comparison|mesh|both]`:
//!   the Table 1 analogue: k-fold cross-validated error per family for each method, C chosen per
//!   fold by an inner k-fold search on the inequality pairs (section 6.1).
//! - `tactile eval --ndcg RANKS.json --model M`: NDCG against user rankings of a few points
//!   (section 6.3).

use crate::commands::train::TrainSettings;
use crate::errors::bad_input;
use crate::fsutil::OutputDir;
use crate::input::{UnitsArg, check_readable, load_mesh};
use crate::model_arg::{compute_saliency, load_model};
use crate::rankings_input::load_rankings;
use crate::ui::{Ui, counted};
use anyhow::Result;
use clap::ValueEnum;
use eval::cv::{CvOptions, CvResult, Ranker, cross_validate};
use eval::metrics::{ErrorCount, pairwise_error};
use eval::splits::Split;
use eval::table::Table;
use saliency::InferOptions;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// The deep ranking (the paper's method).
    Deep,
    /// The linear RankSVM on hand-made shape descriptors (the paper's baseline).
    Ranksvm,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SplitArg {
    /// Comparisons shuffled into folds (the paper's protocol).
    Comparison,
    /// Whole meshes held out: harder, closer to new objects.
    Mesh,
    /// Both tables.
    Both,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The rankings file (JSON Lines; not needed with --ndcg).
    pub rankings: Option<PathBuf>,
    /// Score this model: a profile name (grasp, press, touch) or a model file.
    #[arg(long, value_name = "MODEL")]
    pub model: Option<String>,
    /// Cross-validate with this many folds (the paper uses 5) instead of scoring a model.
    #[arg(long, value_name = "K")]
    pub folds: Option<usize>,
    /// Methods to cross-validate, comma-separated.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "deep,ranksvm"
    )]
    pub methods: Vec<MethodArg>,
    /// How comparisons are split into folds.
    #[arg(long, value_enum, default_value_t = SplitArg::Both)]
    pub split: SplitArg,
    /// Candidate C values, chosen per fold by an inner cross-validation (section 6.1's grid).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.01,0.1,1,10,100,1000,10000",
        value_name = "C,C,.."
    )]
    pub c_grid: Vec<f64>,
    /// Inner folds for choosing C.
    #[arg(long, default_value_t = 5)]
    pub inner_folds: usize,
    /// Passes of the deep method's inner-fold fits that choose C (the final fit of each fold
    /// uses --passes): 7 C values x 5 inner folds per fold at full length would take hours.
    #[arg(long, default_value_t = 10)]
    pub search_passes: u32,
    /// Patch pairs per comparison per pass in the inner-fold fits: with 10 passes, ten view
    /// pairs of each comparison, enough to tell the C values apart (on the default data their
    /// inner errors differ by points below C = 1 and by tenths above).
    #[arg(long, default_value_t = 1)]
    pub search_view_pairs: u32,
    /// Seed of the fold assignment (training seeds derive from it and --seed).
    #[arg(long, default_value_t = 1)]
    pub fold_seed: u64,
    /// NDCG mode: user rankings of points (format in `crates/eval/src/ndcg.rs`).
    #[arg(long, value_name = "RANKS.json")]
    pub ndcg: Option<PathBuf>,
    /// Also write the tables and every fold's details (table.md, results.json) into DIR.
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub train: TrainSettings,
    #[command(flatten)]
    pub units: UnitsArg,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    if let Some(dir) = &args.output {
        crate::fsutil::check_output_dir(dir)?;
    }
    if let Some(ndcg) = &args.ndcg {
        let model = args
            .model
            .as_deref()
            .ok_or_else(|| bad_input("--ndcg needs --model MODEL"))?;
        return run_ndcg(ndcg, model, &args, ui);
    }
    let rankings = args
        .rankings
        .as_ref()
        .ok_or_else(|| bad_input("give a rankings file, or --ndcg RANKS.json --model MODEL"))?;
    match (&args.model, args.folds) {
        (Some(_), Some(_)) => Err(bad_input(
            "give either --model (score a model) or --folds (cross-validate), not both",
        )),
        (Some(m), None) => run_model(rankings, m, &args, ui),
        (None, Some(k)) if k >= 2 => run_cv(rankings, k, &args, ui),
        (None, Some(k)) => Err(bad_input(format!(
            "--folds {k}: cross-validation needs at least 2 folds"
        ))),
        (None, None) => Err(bad_input(
            "give --model MODEL to score a model, or --folds K to cross-validate",
        )),
    }
}

fn families(loaded: &crate::rankings_input::LoadedRankings) -> Vec<String> {
    loaded
        .resolved
        .meshes
        .iter()
        .map(|m| eval::family_of(m))
        .collect()
}

/// Pairwise error of one model per family.
fn run_model(rankings: &Path, model_arg: &str, args: &Args, ui: &Ui) -> Result<()> {
    let (model, path) = load_model(model_arg)?;
    let loaded = load_rankings(rankings, args.units.units, ui)?;
    if model.modality() != loaded.resolved.modality {
        ui.note(format!(
            "note: the model is a `{}` model but the comparisons are `{}`",
            model.modality(),
            loaded.resolved.modality
        ));
    }
    let fam = families(&loaded);
    let quiet = Ui::new(true);
    let bar = ui.progress();
    progress::Progress::start(&bar, "scoring meshes", loaded.meshes.len() as u64);
    let mut scores: Vec<Vec<f32>> = Vec::with_capacity(loaded.meshes.len());
    for (i, m) in loaded.meshes.iter().enumerate() {
        let input =
            crate::input::Input::from_mesh(loaded.base.join(&loaded.resolved.meshes[i]), m.clone());
        scores.push(compute_saliency(&input, &model, &InferOptions::default(), &quiet)?.values);
        progress::Progress::advance(&bar, 1);
    }
    progress::Progress::finish(&bar);
    let score = |m: u32, v: u32| scores[m as usize][v as usize];
    let mut per_family: BTreeMap<String, ErrorCount> = BTreeMap::new();
    let mut overall = ErrorCount::default();
    for p in &loaded.resolved.pairs {
        let e = pairwise_error(&[p], &score);
        per_family
            .entry(fam[p.mesh as usize].clone())
            .or_default()
            .add(e);
        overall.add(e);
    }
    let result = CvResult {
        method: model.kind().to_string(),
        split: Split::Comparison,
        folds: Vec::new(),
        per_family,
        overall,
    };
    let table = Table::from_results(std::slice::from_ref(&result));
    let title = format!(
        "{} on {} ({} comparisons, {})",
        path.display(),
        loaded.name,
        loaded.resolved.pairs.len(),
        counted(loaded.meshes.len(), "mesh")
    );
    let md = format!("{title}\n\n{}", model_table_markdown(&table));
    print!("{md}");
    if let Some(dir) = &args.output {
        write_outputs(
            dir,
            &md,
            &serde_json::json!({ "model": path.display().to_string(), "rankings": loaded.name, "rankings_sha256": loaded.sha256, "result": result }),
            ui,
        )?;
    }
    Ok(())
}

/// The model table has no folds: drop the "C chosen" lines and the split line.
fn model_table_markdown(t: &Table) -> String {
    t.markdown()
        .lines()
        .filter(|l| !l.starts_with("C chosen") && !l.starts_with("Split by"))
        .collect::<Vec<_>>()
        .join("\n")
        .trim_start()
        .to_string()
        + "\n"
}

/// The C values a grid may hold: RankSVM and the deep ranking's loss weight, where the solvers
/// still work in f64 (far outside, the loss overflows or the fit ignores the data).
const MIN_C: f64 = 1e-9;
const MAX_C: f64 = 1e9;

fn run_cv(rankings: &Path, folds: usize, args: &Args, ui: &Ui) -> Result<()> {
    let loaded = load_rankings(rankings, args.units.units, ui)?;
    let fam = families(&loaded);
    let pairs = &loaded.resolved.pairs;
    let splits: Vec<Split> = match args.split {
        SplitArg::Comparison => vec![Split::Comparison],
        SplitArg::Mesh => vec![Split::Mesh],
        SplitArg::Both => vec![Split::Comparison, Split::Mesh],
    };
    // Every fold must hold something out (eval::splits::most_folds), checked before the
    // data is prepared for training.
    for &split in &splits {
        let most = eval::splits::most_folds(pairs, split);
        if folds <= most {
            continue;
        }
        return Err(bad_input(match split {
            Split::Comparison => format!(
                "{}: --folds {folds} is more than its {}: use --folds {} or fewer",
                loaded.name,
                counted(most, "comparison"),
                most.max(2)
            ),
            Split::Mesh => format!(
                "{}: split by mesh, --folds {folds} needs {folds} meshes to hold out, but the file has {}: use {}--split comparison",
                loaded.name,
                counted(most, "mesh"),
                if most >= 2 {
                    format!("--folds {most} or ")
                } else {
                    String::new()
                }
            ),
        }));
    }
    if args.c_grid.is_empty() || args.c_grid.iter().any(|c| !(MIN_C..=MAX_C).contains(c)) {
        return Err(bad_input(format!(
            "--c-grid: give numbers from {MIN_C:e} to {MAX_C:e}, for example 0.01,0.1,1,10,100,1000,10000"
        )));
    }
    // The cross-validation of each split, as every check below and the run itself see it.
    let cv_options = |split: Split| CvOptions {
        folds,
        inner_folds: args.inner_folds,
        c_grid: args.c_grid.clone(),
        split,
        seed: args.fold_seed,
    };
    // The inner search that chooses C needs folds it can fill, too.
    if args.c_grid.len() > 1 {
        if args.inner_folds < 2 {
            return Err(bad_input(format!(
                "--inner-folds {}: choosing among {} C values takes at least 2 inner folds (or give one C value in --c-grid)",
                args.inner_folds,
                args.c_grid.len()
            )));
        }
        let (most, split) = splits
            .iter()
            .map(|&split| {
                (
                    eval::cv::most_inner_folds(pairs, fam.len(), &cv_options(split)),
                    split,
                )
            })
            .min_by_key(|&(most, _)| most)
            .expect("at least one split");
        if args.inner_folds > most {
            return Err(bad_input(format!(
                "{}: --inner-folds {} is more than the {most} comparisons of the smallest training set{}: use --inner-folds {most} or fewer",
                loaded.name,
                args.inner_folds,
                match split {
                    Split::Comparison => "",
                    Split::Mesh => " (split by mesh)",
                }
            )));
        }
    }
    if args.search_passes == 0 || args.search_view_pairs == 0 {
        return Err(bad_input(format!(
            "--search-passes {} --search-view-pairs {}: the inner search's fits need at least 1 of each",
            args.search_passes, args.search_view_pairs
        )));
    }
    let bar = ui.progress();
    let train_options = args.train.options()?;
    // Each method's data is prepared once and shared by every split and fold.
    let mut deep = None;
    let mut linear = None;
    for m in &args.methods {
        match m {
            MethodArg::Deep => {
                let mut r =
                    eval::deep::DeepRanker::new(&loaded.meshes, pairs, train_options.clone(), &bar)
                        .map_err(|e| anyhow::Error::new(e).context(loaded.name.clone()))?;
                let mut search = train_options.clone();
                search.passes = args.search_passes;
                search.view_pairs = args.search_view_pairs;
                // The inner search scores the labelled vertices alone (blending needs every
                // vertex of every mesh run through the network, for each of its many fits).
                search.blend = None;
                r.search_options = Some(search);
                deep = Some(r);
            }
            MethodArg::Ranksvm => {
                progress::Progress::start(&bar, "descriptors", 0);
                linear = Some(eval::linear::LinearRanker::new(
                    &loaded.meshes,
                    pairs,
                    descriptors::FeatureOptions::default(),
                ));
                progress::Progress::finish(&bar);
            }
        }
    }
    let mut markdown = format!(
        "Cross-validation of {} ({} `{}` comparisons, {} of them inequalities, {}), {folds} folds; {}\n\n",
        loaded.name,
        pairs.len(),
        loaded.resolved.modality,
        pairs
            .iter()
            .filter(|p| p.relation == rankings::Relation::More)
            .count(),
        counted(loaded.meshes.len(), "mesh"),
        match args.c_grid.as_slice() {
            [c] => format!("C {c} in every fold (no inner search)"),
            grid => format!("C from {grid:?} by {}-fold inner search", args.inner_folds),
        }
    );
    if let Some(r) = train_options.blend.and_then(|b| b.radius)
        && deep.is_some()
    {
        markdown.insert_str(
            markdown.trim_end().len(),
            &format!(
                "; the deep ranking scored on its blended map (radius {r} of the bounding-box diagonal; the inner search on the vertices alone)"
            ),
        );
    }
    // Every (split, method) cross-validation runs side by side under one progress stage: their
    // fits are independent, and whole fits on the cores use them better than one fit at a time
    // (see eval::cv). RankSVM comes first in each table: the paper's column order.
    let deep_search = deep.as_ref().map(eval::deep::SearchView);
    let t0 = std::time::Instant::now();
    let jobs: Vec<(Split, &dyn Ranker, Option<&dyn Ranker>)> = {
        let mut jobs: Vec<(Split, &dyn Ranker, Option<&dyn Ranker>)> = Vec::new();
        for &split in &splits {
            if let Some(l) = &linear {
                jobs.push((split, l, None));
            }
            if let Some(d) = &deep_search {
                jobs.push((split, d.0, Some(d as &dyn Ranker)));
            }
        }
        jobs
    };
    let inner_runs = if args.c_grid.len() > 1 {
        args.c_grid.len() * args.inner_folds
    } else {
        0
    };
    let steps = (jobs.len() * folds * (inner_runs + 1)) as u64;
    let stage = if jobs.len() == 1 {
        "cross-validation".to_string()
    } else {
        format!("{} cross-validations", jobs.len())
    };
    progress::Progress::start(&bar, &stage, steps);
    let shared = progress::StepsOnly(&bar);
    use rayon::prelude::*;
    let done: Vec<Result<CvResult, String>> = jobs
        .par_iter()
        .map(|&(split, ranker, search)| {
            cross_validate(ranker, search, pairs, &fam, &cv_options(split), &shared)
        })
        .collect();
    progress::Progress::finish(&bar);
    // The jobs are split by split, the same methods in each.
    let per_split = jobs.len() / splits.len().max(1);
    let mut all = Vec::new();
    let mut done = done.into_iter();
    for &split in &splits {
        let results: Vec<CvResult> = done
            .by_ref()
            .take(per_split)
            .collect::<Result<_, String>>()
            .map_err(|e| anyhow::anyhow!(e))?;
        let table = Table::from_results(&results);
        markdown.push_str(&table.markdown());
        markdown.push('\n');
        all.push(serde_json::json!({ "split": split, "table": table, "results": results }));
    }
    let seconds = t0.elapsed().as_secs_f64();
    markdown.push_str(&format!(
        "({seconds:.0} s of cross-validation after loading)\n"
    ));
    // The RankSVM model on all the comparisons, with the C the folds chose most often: a model
    // file `tactile saliency --model` takes, and the Newton steps it needed.
    let mut linear_model = None;
    if let Some(l) = &linear {
        let chosen: Vec<f64> = all
            .iter()
            .flat_map(|s| s["results"].as_array().cloned().unwrap_or_default())
            .filter(|r| r["method"] == "ranksvm")
            .flat_map(|r| r["folds"].as_array().cloned().unwrap_or_default())
            .filter_map(|f| f["chosen_c"].as_f64())
            .collect();
        let c = most_common(&chosen).unwrap_or(1000.0);
        let all_pairs: Vec<&rankings::Pair> = pairs.iter().collect();
        let (model, report) = l.train_model(&all_pairs, c, &loaded.resolved.modality);
        markdown.push_str(&format!(
            "RankSVM on all {} comparisons (C {c}): primal Newton took {} steps ({}; final loss {:.4})\n",
            pairs.len(),
            report.steps,
            if report.converged { "converged" } else { "NOT converged" },
            report.loss
        ));
        linear_model = Some((model, report));
    }
    print!("{markdown}");
    if let Some(dir) = &args.output {
        let doc = serde_json::json!({
            "rankings": loaded.name,
            "rankings_sha256": loaded.sha256,
            "folds": folds,
            "c_grid": args.c_grid,
            "inner_folds": args.inner_folds,
            "search_passes": args.search_passes,
            "search_view_pairs": args.search_view_pairs,
            "passes": train_options.passes,
            "seconds": seconds,
            "splits": all,
            "ranksvm_newton": linear_model.as_ref().map(|(_, r)| r),
        });
        write_outputs(dir, &markdown, &doc, ui)?;
        if let Some((model, _)) = &linear_model {
            let path = dir.join("ranksvm.model.json");
            crate::fsutil::write_atomic(&path, |w| w.write_all(model.to_json().as_bytes()))?;
            ui.note(format!("wrote {} (usable with --model)", path.display()));
        }
    }
    Ok(())
}

/// The most frequent value (the smallest among equally frequent ones).
fn most_common(values: &[f64]) -> Option<f64> {
    let mut best: Option<(usize, f64)> = None;
    for &v in values {
        let n = values.iter().filter(|&&x| x == v).count();
        if best.is_none_or(|(bn, bv)| n > bn || (n == bn && v < bv)) {
            best = Some((n, v));
        }
    }
    best.map(|b| b.1)
}

fn write_outputs(
    dir: &std::path::Path,
    markdown: &str,
    json: &serde_json::Value,
    ui: &Ui,
) -> Result<()> {
    let mut out = OutputDir::create(dir)?;
    out.write("table.md", |w| w.write_all(markdown.as_bytes()))?;
    out.write("results.json", |w| {
        serde_json::to_writer_pretty(&mut *w, json).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    })?;
    out.commit()?;
    ui.note(format!("wrote {}/table.md and results.json", dir.display()));
    Ok(())
}

fn run_ndcg(path: &PathBuf, model_arg: &str, args: &Args, ui: &Ui) -> Result<()> {
    check_readable(path)?;
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("{name}: cannot read: {e}")))?;
    let file = eval::ndcg::NdcgFile::parse(&text).map_err(|e| bad_input(format!("{name}: {e}")))?;
    let (model, model_path) = load_model(model_arg)?;
    if model.modality() != file.modality {
        ui.note(format!(
            "note: the model is a `{}` model but the rankings are `{}`",
            model.modality(),
            file.modality
        ));
    }
    let base = path.parent().map(|p| p.to_path_buf()).unwrap_or_default();
    let quiet = Ui::new(true);
    let mut cache: BTreeMap<String, (String, Vec<f32>)> = BTreeMap::new();
    let mut rows = Vec::new();
    for (i, r) in file.rankings.iter().enumerate() {
        if !cache.contains_key(&r.mesh) {
            let input = load_mesh(&base.join(&r.mesh), args.units.units, &quiet)
                .map_err(|e| e.context(format!("{name}: ranking {i}")))?;
            let s = compute_saliency(&input, &model, &InferOptions::default(), &quiet)?.values;
            cache.insert(r.mesh.clone(), (input.sha256.clone(), s));
        }
        let (sha, s) = &cache[&r.mesh];
        if *sha != r.sha256 {
            return Err(bad_input(format!(
                "{name}: ranking {i}: {} has SHA-256 {sha}, the file says {}: the mesh changed",
                r.mesh, r.sha256
            )));
        }
        for p in &r.points {
            if p.vertex as usize >= s.len() {
                return Err(bad_input(format!(
                    "{name}: ranking {i}: vertex {} does not exist in {} ({} vertices)",
                    p.vertex,
                    r.mesh,
                    s.len()
                )));
            }
        }
        let ranks: Vec<u32> = r.points.iter().map(|p| p.rank).collect();
        let scores: Vec<f32> = r.points.iter().map(|p| s[p.vertex as usize]).collect();
        rows.push((
            r.mesh.clone(),
            r.user.clone().unwrap_or_default(),
            r.points.len(),
            eval::ndcg::ndcg(&ranks, &scores),
        ));
    }
    let mut md = format!(
        "NDCG of {} against {name}\n\n| mesh | user | points | NDCG |\n|---|---|---:|---:|\n",
        model_path.display()
    );
    for (m, u, n, v) in &rows {
        md.push_str(&format!("| {m} | {u} | {n} | {v:.3} |\n"));
    }
    let mean = rows.iter().map(|r| r.3).sum::<f64>() / rows.len().max(1) as f64;
    md.push_str(&format!("| **mean** | | | {mean:.3} |\n"));
    print!("{md}");
    if let Some(dir) = &args.output {
        let json = serde_json::json!({ "model": model_path.display().to_string(), "file": name, "mean": mean,
            "rankings": rows.iter().map(|(m, u, n, v)| serde_json::json!({"mesh": m, "user": u, "points": n, "ndcg": v})).collect::<Vec<_>>() });
        write_outputs(dir, &md, &json, ui)?;
    }
    Ok(())
}
