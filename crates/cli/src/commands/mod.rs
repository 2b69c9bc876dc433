pub mod info;
pub mod print;
pub mod repair;
