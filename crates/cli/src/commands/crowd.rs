//! `tactile crowd --out DIR`: the simulated crowd's training data (paper section 3) at the paper's
//! scale, written as `DIR/<modality>/rankings.jsonl` with its meshes, and `DIR/summary.json`.

use crate::errors::bad_input;
use crate::ui::Ui;
use anyhow::{Context, Result};
use crowd::DataOptions;
use shapes::Modality;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PosingArg {
    Resting,
    Upright,
    AsGenerated,
    Random,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The folder to fill (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Seed of everything: shapes, rotations, the crowd. Same seed, same bytes.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Grasp comparisons (0 skips the modality).
    #[arg(long, default_value_t = 10_000)]
    pub grasp: usize,
    /// Press comparisons.
    #[arg(long, default_value_t = 5_000)]
    pub press: usize,
    /// Touch comparisons.
    #[arg(long, default_value_t = 2_000)]
    pub touch: usize,
    /// Members per family for grasp (13 families).
    #[arg(long, default_value_t = 7)]
    pub grasp_meshes: usize,
    /// Members per family for press (6 families).
    #[arg(long, default_value_t = 7)]
    pub press_meshes: usize,
    /// Members per family for touch (3 families).
    #[arg(long, default_value_t = 6)]
    pub touch_meshes: usize,
    /// Share of comparisons from crowd HITs (the rest from the selection tool).
    #[arg(long, default_value_t = 0.25)]
    pub hit_share: f64,
    /// Share of the non-spammer applicants who click at random on HITs.
    #[arg(long, default_value_t = 0.095)]
    pub careless_share: f64,
    /// Share of applicants who click at random everywhere (stopped by the qualification test).
    #[arg(long, default_value_t = 0.15)]
    pub spammer_share: f64,
    /// How meshes are posed: resting (the default: upright in the +Z-up or +Y-up convention
    /// with a random turn about up, the long tools lying on their side), upright (the tools
    /// standing too), as generated (+Z up), or turned at random altogether.
    #[arg(long, value_enum, default_value_t = PosingArg::Resting)]
    pub posing: PosingArg,
    /// Replace data already in DIR.
    #[arg(long)]
    pub force: bool,
}

fn check_share(name: &str, v: f64) -> Result<()> {
    if !(0.0..=1.0).contains(&v) {
        return Err(bad_input(format!(
            "--{name} must be between 0 and 1, not {v}"
        )));
    }
    Ok(())
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    crate::fsutil::check_output_dir(&args.out)?;
    check_share("hit-share", args.hit_share)?;
    check_share("careless-share", args.careless_share)?;
    check_share("spammer-share", args.spammer_share)?;
    let mut options = DataOptions {
        seed: args.seed,
        hit_share: args.hit_share,
        posing: match args.posing {
            PosingArg::Resting => crowd::dataset::Posing::Resting,
            PosingArg::Upright => crowd::dataset::Posing::Upright,
            PosingArg::AsGenerated => crowd::dataset::Posing::AsGenerated,
            PosingArg::Random => crowd::dataset::Posing::Random,
        },
        ..DataOptions::default()
    };
    options.population.careless_share = args.careless_share;
    options.population.spammer_share = args.spammer_share;
    options.comparisons = [
        (Modality::Grasp, args.grasp, args.grasp_meshes),
        (Modality::Press, args.press, args.press_meshes),
        (Modality::Touch, args.touch, args.touch_meshes),
    ]
    .iter()
    .filter(|(_, n, k)| *n > 0 && *k > 0)
    .map(|&(m, n, _)| (m, n))
    .collect();
    options.meshes_per_family = vec![
        (Modality::Grasp, args.grasp_meshes),
        (Modality::Press, args.press_meshes),
        (Modality::Touch, args.touch_meshes),
    ];
    if options.comparisons.is_empty() {
        return Err(bad_input(
            "nothing to make: every modality has 0 comparisons or 0 meshes",
        ));
    }
    let out = &args.out;
    let names: Vec<&str> = options.comparisons.iter().map(|(m, _)| m.name()).collect();
    let existing = names
        .iter()
        .map(|n| out.join(n))
        .chain([out.join("summary.json")])
        .find(|p| p.exists());
    if let (false, Some(existing)) = (args.force, existing) {
        return Err(bad_input(format!(
            "{} exists already: pass --force to replace the data in {}",
            existing.display(),
            out.display()
        )));
    }
    let bar = ui.progress();
    let data = crowd::simulate(&options, &bar)?;

    // Everything goes to a staging folder first, then replaces the old data folder by folder.
    fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let staging = out.join(format!(".tactile-tmp-{}", std::process::id()));
    let _ = fs::remove_dir_all(&staging);
    let result = (|| -> Result<()> {
        for m in &data.modalities {
            let dir = staging.join(m.modality.name());
            fs::create_dir_all(dir.join("meshes"))?;
            let mut w = std::io::BufWriter::new(fs::File::create(dir.join("rankings.jsonl"))?);
            for c in &m.comparisons {
                rankings::write_line(&mut w, c)?;
            }
            w.flush()?;
            for f in &m.files {
                fs::write(dir.join(&f.path), &f.bytes)?;
            }
        }
        let mut json = serde_json::to_string_pretty(&data.summary)?;
        json.push('\n');
        fs::write(staging.join("summary.json"), json)?;
        for m in &data.modalities {
            replace(
                &staging.join(m.modality.name()),
                &out.join(m.modality.name()),
            )?;
        }
        replace(&staging.join("summary.json"), &out.join("summary.json"))?;
        Ok(())
    })();
    let _ = fs::remove_dir_all(&staging);
    result.with_context(|| format!("cannot write the data in {}", out.display()))?;

    println!(
        "{:<8} {:>7} {:>12} {:>10} {:>10} {:>9} {:>10} {:>9}",
        "modality", "meshes", "comparisons", "from HITs", "HITs", "rejected", "noise", "floor"
    );
    for r in &data.summary.modalities {
        println!(
            "{:<8} {:>7} {:>12} {:>10} {:>10} {:>8.1}% {:>9.1}% {:>8.1}%",
            r.modality.name(),
            r.meshes,
            r.comparisons,
            r.from_hits,
            r.hits.hits_submitted,
            100.0 * r.hits.rejection_rate,
            100.0 * r.more_against_latent_rate,
            100.0 * r.latent_error_rate
        );
    }
    println!(
        "all      {:>7} {:>12} {:>10} {:>10} {:>8.1}%",
        data.summary.meshes,
        data.summary.comparisons,
        data.summary
            .modalities
            .iter()
            .map(|r| r.from_hits)
            .sum::<usize>(),
        data.summary.hits_submitted,
        100.0 * data.summary.rejection_rate
    );
    for r in &data.summary.modalities {
        let floors: Vec<String> = r
            .families
            .iter()
            .map(|(name, f)| format!("{name} {:.1}%", 100.0 * f.latent_error_rate))
            .collect();
        println!("floor, {}: {}", r.modality.name(), floors.join(", "));
    }
    ui.note(format!(
        "wrote {} (noise: share of `more` answers against the latent order; floor: the latent \
         order's own error on them, latent ties counted half, as `tactile eval` scores a model: \
         no model can expect less)",
        out.display()
    ));
    Ok(())
}

/// Moves `from` over `to`, removing what was at `to` first.
fn replace(from: &Path, to: &Path) -> std::io::Result<()> {
    if to.is_dir() {
        fs::remove_dir_all(to)?;
    } else if to.exists() {
        fs::remove_file(to)?;
    }
    fs::rename(from, to)
}
