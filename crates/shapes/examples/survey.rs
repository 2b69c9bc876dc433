//! Generates many members of each family and prints the meshing statistics of the ones that
//! needed retries, dropped specks or failed (a developer tool for finding weak parameter ranges).
//!
//! cargo run --release -p shapes --example survey -- [FAMILY|all] [COUNT] [FIRST_SEED]

use rayon::prelude::*;
use shapes::Family;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let which = args.first().map(String::as_str).unwrap_or("all");
    let count: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    let first: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let families: Vec<Family> = if which == "all" {
        Family::ALL.to_vec()
    } else {
        vec![Family::from_name(which).expect("unknown family")]
    };
    for f in families {
        let t = std::time::Instant::now();
        let rows: Vec<String> = (first..first + count)
            .into_par_iter()
            .filter_map(|seed| match shapes::generate(f, seed) {
                Err(e) => Some(format!("  FAILED {e}")),
                Ok(s) if s.stats.dropped_faces > 0 || s.stats.attempt > 0 => Some(format!(
                    "  seed {seed}: attempt {}, dropped {} of {} raw faces, parts {:?}",
                    s.stats.attempt,
                    s.stats.dropped_faces,
                    s.stats.raw_faces,
                    s.parts.iter().map(|p| p.name.as_str()).collect::<Vec<_>>()
                )),
                Ok(_) => None,
            })
            .collect();
        println!(
            "{}: {} members, {} flagged, {:.1}s",
            f.name(),
            count,
            rows.len(),
            t.elapsed().as_secs_f32()
        );
        for r in rows {
            println!("{r}");
        }
    }
}
