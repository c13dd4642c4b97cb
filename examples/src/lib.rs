#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]

pub mod autopilot;
pub mod camera;
pub mod cli;
pub mod detector;
pub mod faults;
pub mod frame;
pub mod metrics;
pub mod mower;
pub mod output;
pub mod report;
pub mod route_file;
pub mod run;
pub mod scenario;
pub mod site;
pub mod spatial;
pub mod step_times;
pub mod svg;
pub mod tracker;
pub mod trial;
pub mod vehicle;
pub mod world;
