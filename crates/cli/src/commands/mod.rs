pub mod info;
pub mod repair;
