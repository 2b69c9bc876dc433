pub mod hits;
pub mod info;
pub mod label;
pub mod repair;
