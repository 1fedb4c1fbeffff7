//! spinwing's integration tests: one binary, a module per area.

mod cli;
mod demo;
mod laws;
mod layers;
mod params;
mod reading;
mod reduced;
mod render;
mod rigid;
mod study;
mod video;
