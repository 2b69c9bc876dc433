//! `tactile`: the command-line front end. Parses arguments (clap), loads inputs at the edge
//! (units, file names in messages), calls the library stages, writes outputs atomically, and maps
//! errors to exit codes: 0 success, 2 bad input or usage, 1 any other failure.

mod colormap;
mod commands;
mod errors;
mod fsutil;
mod input;
mod model_arg;
mod pathutil;
mod rankings_input;
mod saliency_file;
mod ui;

use clap::{Parser, Subcommand};

/// Tactile mesh saliency for makers: where a hand grasps, presses or touches a 3D mesh, and what
/// to make each region of.
#[derive(Parser, Debug)]
#[command(name = "tactile", version, about, long_about = None, propagate_version = true)]
struct Cli {
    /// Print nothing but errors (no progress bars, no notes).
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Check a mesh: counts, defects, components, watertightness, volume.
    Info(commands::info::Args),
    /// Weld, drop degenerate and duplicate faces, orient consistently and outward; write OUT.
    Repair(commands::repair::Args),
    /// Label pairs of vertices in the browser (the direct-selection tool); writes rankings.
    Label(commands::label::Args),
    /// Crowd rankings through Mechanical Turk: `hits make` and `hits ingest`.
    Hits(commands::hits::Args),
    /// Papercraft nets (paper 7.1): simplify, cluster saliency onto paper stocks, unfold, and
    /// write one SVG per page per stock plus report.json and report.html into DIR.
    Papercraft(commands::papercraft::Args),
    /// Learn a saliency model from pairwise comparisons (a rankings file); write the model and
    /// its loss curve.
    Train(commands::train::Args),
    /// How good a model is (paper section 6): pairwise error per family, k-fold
    /// cross-validation of the deep ranking against RankSVM (Table 1), or NDCG.
    Eval(commands::eval::Args),
    /// Per-vertex saliency and confidence of a mesh with a model; CSV, PLY or JSON.
    Saliency(commands::saliency::Args),
    /// Each view's depth image and per-pixel saliency as PNG (paper figure 10).
    Views(commands::views::Args),
    /// Multi-material print from per-vertex saliency: softer material where the hand grasps;
    /// writes a 3MF, one STL per part, report.json and report.html into DIR.
    Print(commands::print::Args),
    /// Draw the saliency map or a rendering suggestion (heat, clusters, wear, grip) to PNG, or
    /// export it as PLY with vertex colours or binary glTF with a material per cluster.
    Render(commands::render::Args),
    /// Write the material-suggestion report: one self-contained HTML file.
    Report(commands::report::Args),
    /// Write one procedural object of a training family (parts as OBJ groups); --list lists them.
    Shapes(commands::shapes::Args),
    /// Make the simulated crowd's training data: rankings and meshes per modality.
    Crowd(commands::crowd::Args),
}

fn main() {
    let cli = Cli::parse();
    let ui = ui::Ui::new(cli.quiet);
    let result = match cli.command {
        Command::Info(a) => commands::info::run(a, &ui),
        Command::Repair(a) => commands::repair::run(a, &ui),
        Command::Label(a) => commands::label::run(a, &ui),
        Command::Hits(a) => commands::hits::run(a, &ui),
        Command::Papercraft(a) => commands::papercraft::run(a, &ui),
        Command::Train(a) => commands::train::run(a, &ui),
        Command::Eval(a) => commands::eval::run(a, &ui),
        Command::Saliency(a) => commands::saliency::run(a, &ui),
        Command::Views(a) => commands::views::run(a, &ui),
        Command::Print(a) => commands::print::run(a, &ui),
        Command::Render(a) => commands::render::run(a, &ui),
        Command::Report(a) => commands::report::run(a, &ui),
        Command::Shapes(a) => commands::shapes::run(a, &ui),
        Command::Crowd(a) => commands::crowd::run(a, &ui),
    };
    if let Err(err) = result {
        ui::say(&format!("error: {err:#}"));
        std::process::exit(errors::exit_code(&err));
    }
}
