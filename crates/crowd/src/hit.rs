//! The crowdsourcing campaign (paper section 3, first method): a qualification test, then HITs of
//! 24 images of which 4 are hidden controls; a HIT is accepted only when enough controls are
//! answered right, and only accepted HITs' answers become data.

use crate::items::{ImageOptions, Subject, View, image_pair, render_views};
use crate::worker::{Answer, Setting, Worker, WorkerKind, answer_in, truth};
use rand::seq::SliceRandom;
use rand::{Rng, RngExt};
use serde::Serialize;
use std::collections::BTreeMap;

/// Settings of the campaign (defaults are the paper's).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HitOptions {
    /// Images per HIT. Default 24.
    pub images_per_hit: usize,
    /// Control images hidden in each HIT. Default 4.
    pub controls_per_hit: usize,
    /// Controls a HIT needs right to be accepted. Default 3.
    pub controls_to_pass: usize,
    /// Images in the qualification test. Default 5.
    pub qualification_items: usize,
    /// Right answers needed to qualify. Default 4.
    pub qualification_to_pass: usize,
    /// Controls and qualification images show pairs whose latent saliency differs by at least
    /// this much (clear-cut answers, never `same`). Default 0.35.
    pub control_gap: f32,
    /// Control images made once, from which every HIT draws its controls. Default 60.
    pub control_pool: usize,
    /// Views rendered per mesh, from which HIT images are drawn. Default 16.
    pub views_per_mesh: usize,
    pub images: ImageOptions,
}

impl Default for HitOptions {
    fn default() -> Self {
        HitOptions {
            images_per_hit: 24,
            controls_per_hit: 4,
            controls_to_pass: 3,
            qualification_items: 5,
            qualification_to_pass: 4,
            control_gap: 0.35,
            control_pool: 60,
            views_per_mesh: 16,
            images: ImageOptions::default(),
        }
    }
}

/// One answered pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Labelled {
    /// Index into the subjects.
    pub subject: u32,
    pub a: u32,
    pub b: u32,
    pub answer: Answer,
    /// Index into the workers (HITs) or the tool users.
    pub worker: u32,
}

/// A control or qualification image: a clear-cut pair and its right answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnownItem {
    pub subject: u32,
    pub a: u32,
    pub b: u32,
    pub right: Answer,
}

/// Counts by worker kind.
pub type ByKind = BTreeMap<&'static str, usize>;

fn kind_name(k: WorkerKind) -> &'static str {
    match k {
        WorkerKind::Diligent => "diligent",
        WorkerKind::Careless => "careless",
        WorkerKind::Spammer => "spammer",
    }
}

/// What the campaign did.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct HitReport {
    pub applicants: ByKind,
    pub qualified: ByKind,
    pub hits_submitted: usize,
    pub hits_accepted: usize,
    pub hits_rejected: usize,
    /// Rejected HITs over submitted HITs (the paper: 8.6 %).
    pub rejection_rate: f64,
    pub submitted_by_kind: ByKind,
    pub rejected_by_kind: ByKind,
    /// Answers kept (the non-control images of accepted HITs).
    pub answers: usize,
}

/// Why a campaign could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CampaignError {
    #[error(
        "no worker passed the qualification test ({0} applicants): recruit more or make the test easier"
    )]
    NobodyQualified(usize),
    #[error(
        "could not find {0} clear-cut pairs (latent gap at least {1}) for controls: the meshes' saliency is too flat"
    )]
    NoControls(usize, f32),
    #[error("there are no meshes to label")]
    NoSubjects,
}

/// Draws a clear-cut pair from the subjects (for controls and the qualification test).
pub fn known_item(
    subjects: &[Subject],
    views: &[Vec<View>],
    options: &HitOptions,
    rng: &mut impl Rng,
) -> Option<KnownItem> {
    for _ in 0..400 {
        let s = rng.random_range(0..subjects.len());
        let Some((a, b)) = image_pair(&subjects[s], &views[s], &options.images, rng) else {
            continue;
        };
        let l = subjects[s].latent;
        if (l[a as usize] - l[b as usize]).abs() >= options.control_gap {
            return Some(KnownItem {
                subject: s as u32,
                a,
                b,
                right: truth(l[a as usize], l[b as usize], 0.0),
            });
        }
    }
    None
}

/// Runs the qualification test: the same `qualification_items` images for every applicant.
/// Returns the indices of those who passed.
pub fn qualify(
    subjects: &[Subject],
    views: &[Vec<View>],
    workers: &[Worker],
    options: &HitOptions,
    rng: &mut impl Rng,
    report: &mut HitReport,
) -> Result<Vec<u32>, CampaignError> {
    let test: Vec<KnownItem> = (0..options.qualification_items)
        .map(|_| known_item(subjects, views, options, rng))
        .collect::<Option<_>>()
        .ok_or(CampaignError::NoControls(
            options.qualification_items,
            options.control_gap,
        ))?;
    let mut passed = Vec::new();
    for (i, w) in workers.iter().enumerate() {
        *report.applicants.entry(kind_name(w.kind)).or_default() += 1;
        let right = test
            .iter()
            .filter(|t| {
                let l = subjects[t.subject as usize].latent;
                answer_in(
                    w,
                    Setting::Qualification,
                    l[t.a as usize],
                    l[t.b as usize],
                    rng,
                ) == t.right
            })
            .count();
        if right >= options.qualification_to_pass {
            passed.push(i as u32);
            *report.qualified.entry(kind_name(w.kind)).or_default() += 1;
        }
    }
    if passed.is_empty() {
        return Err(CampaignError::NobodyQualified(workers.len()));
    }
    Ok(passed)
}

/// Runs HITs until accepted HITs hold at least `target` answers. Images cycle over the subjects
/// in a shuffled order so every mesh gets about the same number. HITs go to the qualified workers
/// in turn (a fresh shuffled order each round), so every worker does about as many HITs and the
/// share of HITs answered at random is the share of such workers among the qualified.
pub fn run_campaign(
    subjects: &[Subject],
    workers: &[Worker],
    target: usize,
    options: &HitOptions,
    rng: &mut impl Rng,
) -> Result<(Vec<Labelled>, HitReport), CampaignError> {
    if subjects.is_empty() {
        return Err(CampaignError::NoSubjects);
    }
    let mut report = HitReport::default();
    let views = render_views(
        subjects,
        options.views_per_mesh.max(1),
        &options.images,
        rng.random(),
    );
    let qualified = qualify(subjects, &views, workers, options, rng, &mut report)?;
    let pool: Vec<KnownItem> = (0..options.control_pool.max(options.controls_per_hit))
        .map(|_| known_item(subjects, &views, options, rng))
        .collect::<Option<_>>()
        .ok_or(CampaignError::NoControls(
            options.control_pool,
            options.control_gap,
        ))?;
    let per_hit = options
        .images_per_hit
        .saturating_sub(options.controls_per_hit)
        .max(1);
    let mut order: Vec<u32> = (0..subjects.len() as u32).collect();
    order.shuffle(rng);
    let mut next = 0usize;
    let mut turn: Vec<u32> = Vec::new();
    let mut kept = Vec::new();
    let max_hits = 20 * target.div_ceil(per_hit) + 100;
    while kept.len() < target && report.hits_submitted < max_hits {
        // Assemble a HIT: task images then controls, shown in a random order.
        let mut images: Vec<(Option<Answer>, u32, u32, u32)> =
            Vec::with_capacity(options.images_per_hit);
        while images.len() < per_hit {
            let s = order[next % order.len()];
            next += 1;
            if let Some((a, b)) = image_pair(
                &subjects[s as usize],
                &views[s as usize],
                &options.images,
                rng,
            ) {
                images.push((None, s, a, b));
            }
        }
        // Four distinct controls from the pool.
        for i in rand::seq::index::sample(rng, pool.len(), options.controls_per_hit) {
            let c = pool[i];
            images.push((Some(c.right), c.subject, c.a, c.b));
        }
        images.shuffle(rng);
        if turn.is_empty() {
            turn = qualified.clone();
            turn.shuffle(rng);
        }
        let wi = turn.pop().expect("refilled");
        let w = &workers[wi as usize];
        let answers: Vec<Answer> = images
            .iter()
            .map(|&(_, s, a, b)| {
                let l = subjects[s as usize].latent;
                answer_in(w, Setting::Task, l[a as usize], l[b as usize], rng)
            })
            .collect();
        let controls_right = images
            .iter()
            .zip(&answers)
            .filter(|((right, ..), given)| right.is_some_and(|r| r == **given))
            .count();
        report.hits_submitted += 1;
        *report
            .submitted_by_kind
            .entry(kind_name(w.kind))
            .or_default() += 1;
        if controls_right >= options.controls_to_pass {
            report.hits_accepted += 1;
            for (&(right, s, a, b), &answer) in images.iter().zip(&answers) {
                if right.is_none() {
                    kept.push(Labelled {
                        subject: s,
                        a,
                        b,
                        answer,
                        worker: wi,
                    });
                }
            }
        } else {
            report.hits_rejected += 1;
            *report
                .rejected_by_kind
                .entry(kind_name(w.kind))
                .or_default() += 1;
        }
    }
    report.rejection_rate = report.hits_rejected as f64 / report.hits_submitted.max(1) as f64;
    report.answers = kept.len();
    Ok((kept, report))
}
