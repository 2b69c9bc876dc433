pub mod info;
pub mod papercraft;
pub mod print;
pub mod repair;
pub mod saliency;
pub mod train;
pub mod views;
