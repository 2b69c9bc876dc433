//! A simulated crowd that reproduces the paper's data collection (section 3), so `tactile` can
//! make training data where no real crowd data is published.
//!
//! - [`worker`]: how one person answers a pair (perception noise, `same` for small differences;
//!   careless workers and spammers click at random). Reusable to answer real HIT files.
//! - [`items`]: which pairs people see: two vertices visible in one rendered view (HIT images),
//!   or spread over the whole mesh (the selection tool).
//! - [`hit`]: the crowdsourcing campaign: a qualification test (at least 4 of 5 right), HITs of
//!   24 images with 4 hidden controls (at least 3 right to be accepted), the rejection rate.
//! - [`tool`]: the direct-selection tool: trained users, pairs over the whole mesh, never rejected.
//! - [`dataset`]: all of it over about 150 randomly rotated procedural meshes, as rankings lines
//!   and mesh files.

pub mod dataset;
pub mod hit;
pub mod items;
pub mod tool;
pub mod worker;

pub use dataset::{DataError, DataOptions, Dataset, simulate};
pub use worker::{Answer, Worker, WorkerKind, answer};
