pub mod info;
pub mod render;
pub mod repair;
pub mod report;
