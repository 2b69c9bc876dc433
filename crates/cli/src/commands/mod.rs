pub mod hits;
pub mod info;
pub mod label;
pub mod papercraft;
pub mod repair;
pub mod saliency;
pub mod train;
pub mod views;
