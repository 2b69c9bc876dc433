//! The worker model: how one person answers "which of these two vertices is more likely to be
//! grasped (pressed, touched), or are they the same?" (paper section 3, figure 2).
//!
//! A worker perceives each vertex's latent saliency with Gaussian noise and answers `same` when
//! the two perceived values differ by less than their `same_threshold`; otherwise the vertex
//! perceived higher. The noise grows with the saliency perceived, as Weber's law has it for
//! magnitudes: on a vertex of latent `l` its standard deviation is
//! `noise * (l + weber_offset) / (0.5 + weber_offset)` (`noise` at mid saliency; with the default
//! offset 0.25, a third of it where nothing invites the hand, 1.67 times it at the top). Two
//! points of a bare panel are seen as equally unlikely to be pressed; two points of one handle
//! are harder to call. With noise the same everywhere, careful workers answered `more` on a
//! quarter of the pairs of two points of a microwave's bare housing, a coin flip nothing on the
//! mesh predicts: the latent order itself then scored 10.8% wrong on the microwaves' answers,
//! which the paper's Table 1 (1.1 to 4.3% for its models) rules out for its crowd.
//!
//! Careless workers click at random on HIT images, where they cannot tell control images from
//! the rest, but pay attention on the qualification test, which is announced as a test; spammers
//! click at random everywhere.
//! Other tools (issue 9's HIT ingest) reuse this module to answer real HIT files.

use rand::{Rng, RngExt};
use rand_distr::StandardNormal;
use serde::Serialize;

/// How a worker behaves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WorkerKind {
    /// Answers from perception every time.
    Diligent,
    /// Attentive on the qualification test, random on HIT images (including the hidden controls).
    Careless,
    /// Random on everything, the qualification test included.
    Spammer,
}

/// One worker.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Worker {
    /// Written as the `worker` field of every comparison this worker answers.
    pub id: String,
    pub kind: WorkerKind,
    /// Standard deviation of the perception noise on a vertex of mid saliency (0.5; saliency in
    /// [0, 1]).
    pub noise: f32,
    /// Weber's-law offset of the noise (module docs); `None`: the same noise at every saliency.
    pub weber_offset: Option<f32>,
    /// Perceived differences below this are answered `same`.
    pub same_threshold: f32,
}

/// One answer: vertex A is more salient, vertex B is, or they are the same.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Answer {
    A,
    B,
    Same,
}

impl Answer {
    /// As a rankings comparison between vertices `a` and `b`: `(more, less, relation)`, with the
    /// more salient vertex first for `more` (the rankings format's convention).
    pub fn to_pair(self, a: u32, b: u32) -> (u32, u32, rankings::Relation) {
        match self {
            Answer::A => (a, b, rankings::Relation::More),
            Answer::B => (b, a, rankings::Relation::More),
            Answer::Same => (a, b, rankings::Relation::Same),
        }
    }
}

/// Where an answer is given: careless workers behave differently on each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Setting {
    /// The qualification test before any HIT (announced as a test).
    Qualification,
    /// An image in a HIT (controls are hidden among the others), or a pair in the selection tool.
    Task,
}

/// The answer of a noiseless observer: `same` below `same_threshold`, else the higher vertex.
pub fn truth(latent_a: f32, latent_b: f32, same_threshold: f32) -> Answer {
    let d = latent_a - latent_b;
    if d.abs() < same_threshold {
        Answer::Same
    } else if d > 0.0 {
        Answer::A
    } else {
        Answer::B
    }
}

/// A uniformly random click among A, B and same.
pub fn random_answer(rng: &mut impl Rng) -> Answer {
    match rng.random_range(0..3) {
        0 => Answer::A,
        1 => Answer::B,
        _ => Answer::Same,
    }
}

/// `worker`'s answer on a HIT image or in the tool, given the two vertices' latent saliency.
pub fn answer(worker: &Worker, latent_a: f32, latent_b: f32, rng: &mut impl Rng) -> Answer {
    answer_in(worker, Setting::Task, latent_a, latent_b, rng)
}

/// `worker`'s answer in a given setting.
pub fn answer_in(
    worker: &Worker,
    setting: Setting,
    latent_a: f32,
    latent_b: f32,
    rng: &mut impl Rng,
) -> Answer {
    let attentive = match (worker.kind, setting) {
        (WorkerKind::Diligent, _) => true,
        (WorkerKind::Careless, Setting::Qualification) => true,
        (WorkerKind::Careless, Setting::Task) => false,
        (WorkerKind::Spammer, _) => false,
    };
    if !attentive {
        return random_answer(rng);
    }
    let sd = |l: f32| {
        let weber = match worker.weber_offset {
            Some(w) => (l.max(0.0) + w) / (0.5 + w),
            None => 1.0,
        };
        (worker.noise * weber).max(0.0)
    };
    let pa = latent_a + sd(latent_a) * rng.sample::<f32, _>(StandardNormal);
    let pb = latent_b + sd(latent_b) * rng.sample::<f32, _>(StandardNormal);
    truth(pa, pb, worker.same_threshold)
}

/// Ranges the population is drawn from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PopulationOptions {
    /// How many people take the qualification test. Default 130 (the paper had 118 workers).
    pub applicants: usize,
    /// Share of applicants who click at random everywhere (rounded to a whole number of people).
    /// Default 0.15.
    pub spammer_share: f64,
    /// Share of the other applicants who click at random on HIT images (rounded to a whole
    /// number). Default 0.095: with the controls catching 8 in 9 random HITs, about the paper's
    /// 8.6 % of HITs are rejected.
    pub careless_share: f64,
    /// Perception noise of crowd workers (at mid saliency), drawn uniformly in this range.
    /// Default 0.015 to 0.04.
    pub noise: (f32, f32),
    /// Weber's-law offset of every worker's noise (module docs). Default `Some(0.25)`; `None`
    /// keeps the noise the same at every saliency (the data before this setting).
    pub weber_offset: Option<f32>,
    /// `same` thresholds of crowd workers, uniformly in this range. Default 0.05 to 0.10: people
    /// say `same` rather than guess when two points look alike.
    pub same_threshold: (f32, f32),
    /// How many people use the selection tool (all diligent and trained). Default 30 (the paper).
    pub tool_users: usize,
    /// Perception noise of tool users. Default 0.01 to 0.025.
    pub tool_noise: (f32, f32),
    /// `same` thresholds of tool users. Default 0.04 to 0.08.
    pub tool_same_threshold: (f32, f32),
}

impl Default for PopulationOptions {
    fn default() -> Self {
        PopulationOptions {
            applicants: 130,
            spammer_share: 0.15,
            careless_share: 0.095,
            noise: (0.015, 0.04),
            weber_offset: Some(0.25),
            same_threshold: (0.05, 0.10),
            tool_users: 30,
            tool_noise: (0.01, 0.025),
            tool_same_threshold: (0.04, 0.08),
        }
    }
}

fn uniform(rng: &mut impl Rng, (lo, hi): (f32, f32)) -> f32 {
    if hi > lo {
        lo + (hi - lo) * rng.random::<f32>()
    } else {
        lo
    }
}

/// The crowd applicants (`w000`, `w001`, ...): exactly the configured numbers of spammers and
/// careless workers (rounded), in random positions, perception drawn from `options`.
pub fn recruit(options: &PopulationOptions, rng: &mut impl Rng) -> Vec<Worker> {
    use rand::seq::SliceRandom;
    let n = options.applicants;
    let spammers = ((n as f64) * options.spammer_share.clamp(0.0, 1.0)).round() as usize;
    let careless =
        (((n - spammers) as f64) * options.careless_share.clamp(0.0, 1.0)).round() as usize;
    let mut kinds: Vec<WorkerKind> = (0..n)
        .map(|i| {
            if i < spammers {
                WorkerKind::Spammer
            } else if i < spammers + careless {
                WorkerKind::Careless
            } else {
                WorkerKind::Diligent
            }
        })
        .collect();
    kinds.shuffle(rng);
    kinds
        .into_iter()
        .enumerate()
        .map(|(i, kind)| Worker {
            id: format!("w{i:03}"),
            kind,
            noise: uniform(rng, options.noise),
            weber_offset: options.weber_offset,
            same_threshold: uniform(rng, options.same_threshold),
        })
        .collect()
}

/// The selection-tool users (`u00`, `u01`, ...), all diligent.
pub fn recruit_tool_users(options: &PopulationOptions, rng: &mut impl Rng) -> Vec<Worker> {
    (0..options.tool_users)
        .map(|i| Worker {
            id: format!("u{i:02}"),
            kind: WorkerKind::Diligent,
            noise: uniform(rng, options.tool_noise),
            weber_offset: options.weber_offset,
            same_threshold: uniform(rng, options.tool_same_threshold),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn worker(kind: WorkerKind) -> Worker {
        Worker {
            id: "w".into(),
            kind,
            noise: 0.05,
            weber_offset: Some(0.25),
            same_threshold: 0.06,
        }
    }

    #[test]
    fn ties_are_answered_same_more_often_where_little_invites_the_hand() {
        // Weber's law: sd 0.05 * 0.3 / 0.75 = 0.02 at latent 0.05, 0.05 * 1.2 / 0.75 = 0.08 at
        // 0.95, so |N(0, sd sqrt 2)| < 0.06 has probability 0.966 and 0.40.
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let w = worker(WorkerKind::Diligent);
        let n = 4000;
        let same_at = |l: f32, rng: &mut ChaCha8Rng| {
            (0..n)
                .filter(|_| answer(&w, l, l, rng) == Answer::Same)
                .count() as f64
                / n as f64
        };
        let low = same_at(0.05, &mut rng);
        let high = same_at(0.95, &mut rng);
        assert!((low - 0.966).abs() < 0.02, "{low}");
        assert!((high - 0.40).abs() < 0.04, "{high}");
        // Without the offset the noise is the same everywhere.
        let flat = Worker {
            weber_offset: None,
            ..w.clone()
        };
        let same = (0..n)
            .filter(|_| answer(&flat, 0.05, 0.05, &mut rng) == Answer::Same)
            .count() as f64
            / n as f64;
        assert!((same - 0.60).abs() < 0.04, "{same}");
    }

    #[test]
    fn diligent_workers_follow_the_latent_order_and_say_same_for_close_pairs() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let w = worker(WorkerKind::Diligent);
        let n = 4000;
        let clear = (0..n)
            .filter(|_| answer(&w, 0.9, 0.3, &mut rng) == Answer::A)
            .count();
        assert!(clear > n * 99 / 100, "{clear}");
        let same = (0..n)
            .filter(|_| answer(&w, 0.5, 0.5, &mut rng) == Answer::Same)
            .count();
        // |N(0, 0.05 sqrt 2)| < 0.06 has probability 0.60.
        assert!((same as f64 / n as f64 - 0.60).abs() < 0.04, "{same}");
    }

    #[test]
    fn careless_workers_are_random_on_tasks_but_not_on_the_test() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let w = worker(WorkerKind::Careless);
        let n = 6000;
        let right = (0..n)
            .filter(|_| answer(&w, 0.9, 0.1, &mut rng) == Answer::A)
            .count();
        assert!(
            (right as f64 / n as f64 - 1.0 / 3.0).abs() < 0.03,
            "{right}"
        );
        let test = (0..n)
            .filter(|_| answer_in(&w, Setting::Qualification, 0.9, 0.1, &mut rng) == Answer::A)
            .count();
        assert!(test > n * 99 / 100);
        let s = worker(WorkerKind::Spammer);
        let test = (0..n)
            .filter(|_| answer_in(&s, Setting::Qualification, 0.9, 0.1, &mut rng) == Answer::A)
            .count();
        assert!((test as f64 / n as f64 - 1.0 / 3.0).abs() < 0.03);
    }

    #[test]
    fn answers_map_to_rankings_with_the_more_salient_vertex_first() {
        use rankings::Relation;
        assert_eq!(Answer::A.to_pair(3, 7), (3, 7, Relation::More));
        assert_eq!(Answer::B.to_pair(3, 7), (7, 3, Relation::More));
        assert_eq!(Answer::Same.to_pair(3, 7), (3, 7, Relation::Same));
    }
}
