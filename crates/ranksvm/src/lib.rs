//! The paper's linear baseline (section 6.2, Table 1 "RankSVM"): a saliency that is a dot product
//! `w · f(v)` of a weight vector and a vertex's hand-made features (the `descriptors` crate),
//! trained with the same loss as the deep ranking (equation 1) with the linear function in place
//! of the network:
//!
//! ```text
//! L(w) = ½‖w‖² + C/|I| Σ_I max(0, 1 − w·(x_A − x_B))² + C/|E| Σ_E (w·(x_C − x_D))²
//! ```
//!
//! minimised by the primal Newton method of Chapelle and Keerthi (2010, "Efficient algorithms for
//! ranking with SVMs"), with the equality terms added as Parikh and Grauman (2011, "Relative
//! attributes") do. The loss is convex and piecewise quadratic: each Newton step solves
//! `H s = −g` over the currently active inequality pairs (those inside the margin) and every
//! equality pair, followed by an exact line search along `s`; it converges in a handful of steps.
//!
//! Features are standardised (zero mean, unit variance over the training vertices) before
//! training; the model keeps the mean and scale so scoring a new mesh applies the same transform.

pub mod model;
pub mod newton;

pub use model::{LinearModel, MODEL_KIND, ModelError};
pub use newton::{NewtonOptions, NewtonReport, Pairs, train_newton};
