//! Writing answers as Mechanical Turk's batch results CSV (the columns [`crate::ingest`] reads:
//! `HITId`, `AssignmentId`, `WorkerId`, `AssignmentStatus`, `Input.hit_id`, `Input.image_NN`,
//! `Answer.qNN`). Used to feed simulated crowds through the same ingestion as real ones.

use crate::manifest::{Answer, Manifest, QUALIFICATION_ID};
use crate::mturk::{column, field};

/// One submitted assignment: who answered which HIT (its id in the manifest, or
/// `qualification`) and the answer per slot (`None`: left blank).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Submitted {
    pub worker: String,
    pub hit: String,
    pub answers: Vec<Option<Answer>>,
}

/// The results CSV for `submitted`, in order. Assignment ids are `{worker}-{hit}` (MTurk lets a
/// worker take each HIT once).
pub fn results_csv(m: &Manifest, submitted: &[Submitted]) -> String {
    let width = m.settings.per_hit.max(m.settings.qualification_items);
    let mut header: Vec<String> = [
        "HITId",
        "AssignmentId",
        "WorkerId",
        "AssignmentStatus",
        "Input.hit_id",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend((1..=width).map(|s| format!("Input.{}", column(s))));
    header.extend((1..=width).map(|s| format!("Answer.{}", field(s))));
    let mut rows = vec![header];
    for s in submitted {
        let items: &[usize] = if s.hit == QUALIFICATION_ID {
            &m.qualification.items
        } else {
            m.hits
                .iter()
                .find(|h| h.id == s.hit)
                .map(|h| h.items.as_slice())
                .unwrap_or(&[])
        };
        let mut row = vec![
            format!("HIT-{}", s.hit),
            format!("{}-{}", s.worker, s.hit),
            s.worker.clone(),
            "Submitted".to_string(),
            s.hit.clone(),
        ];
        row.extend((0..width).map(|i| items.get(i).map(|&im| m.image_url(im)).unwrap_or_default()));
        row.extend((0..width).map(|i| {
            s.answers
                .get(i)
                .copied()
                .flatten()
                .map(|a| a.as_str().to_string())
                .unwrap_or_default()
        }));
        rows.push(row);
    }
    crate::csv::write(&rows)
}
