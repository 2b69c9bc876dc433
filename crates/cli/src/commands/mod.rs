pub mod info;
pub mod papercraft;
pub mod repair;
