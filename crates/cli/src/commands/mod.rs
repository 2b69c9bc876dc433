pub mod crowd;
pub mod info;
pub mod repair;
pub mod shapes;
