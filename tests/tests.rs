//! spinwing's integration tests: one binary, a module per area.

mod cli;
mod commands;
mod contact;
mod debugging;
mod demo;
mod drive;
mod export;
mod flight;
mod flight_pictures;
mod fuzz;
mod hover;
mod laws;
mod layers;
mod params;
mod python;
mod reading;
mod reduced;
mod reliability;
mod render;
mod rigid;
mod step;
mod study;
mod video;
