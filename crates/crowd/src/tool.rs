//! The direct-selection tool (paper section 3, second method): a trained user turns the mesh in
//! 3-D, clicks two vertices anywhere on it and keys in the answer. Users were asked to select
//! vertices over the whole mesh, and their data was never rejected. Vertices are drawn by
//! [`crate::items::Subject::tool_weight`] within regions spread over the surface.

use crate::hit::Labelled;
use crate::items::{Regions, Subject};
use crate::worker::{Worker, answer};
use rand::seq::SliceRandom;
use rand::{Rng, RngExt};
use serde::Serialize;

/// Settings of the tool sessions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ToolOptions {
    /// Regions a mesh is split into to spread the clicks. Default 12.
    pub regions: usize,
    /// Share of pairs with both vertices in one region (neighbouring points). Default 0.3.
    pub same_region_share: f64,
    /// Pairs a user labels on one mesh in one sitting. Default 40.
    pub session_pairs: usize,
}

impl Default for ToolOptions {
    fn default() -> Self {
        ToolOptions {
            regions: 12,
            same_region_share: 0.3,
            session_pairs: 40,
        }
    }
}

/// `target` answers spread evenly over the subjects, each mesh's share labelled in sessions by
/// random users; the first vertex of each pair cycles through the regions in a shuffled order.
pub fn run_tool(
    subjects: &[Subject],
    users: &[Worker],
    target: usize,
    options: &ToolOptions,
    rng: &mut impl Rng,
) -> Vec<Labelled> {
    let mut out = Vec::with_capacity(target);
    if subjects.is_empty() || users.is_empty() {
        return out;
    }
    let n = subjects.len();
    for (s, subject) in subjects.iter().enumerate() {
        let quota = target / n + usize::from(s < target % n);
        let regions = Regions::new(subject.mesh, options.regions, rng);
        let k = regions.members.len();
        let mut cycle: Vec<usize> = (0..k).collect();
        let mut done = 0;
        while done < quota {
            let user = rng.random_range(0..users.len()) as u32;
            cycle.shuffle(rng);
            let session = options.session_pairs.min(quota - done);
            for i in 0..session {
                let ra = cycle[i % k];
                let rb = if k == 1 || rng.random_bool(options.same_region_share) {
                    ra
                } else {
                    (ra + rng.random_range(1..k)) % k
                };
                let a = regions.draw(ra, subject.tool_weight, rng);
                let mut b = regions.draw(rb, subject.tool_weight, rng);
                if b == a {
                    b = regions.draw((ra + 1) % k, subject.tool_weight, rng);
                    if b == a {
                        continue;
                    }
                }
                let l = subject.latent;
                let ans = answer(&users[user as usize], l[a as usize], l[b as usize], rng);
                out.push(Labelled {
                    subject: s as u32,
                    a,
                    b,
                    answer: ans,
                    worker: user,
                });
                done += 1;
            }
        }
    }
    out
}
