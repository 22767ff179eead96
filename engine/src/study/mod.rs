//! Layers 7 to 10: what is built from runs. Experiments over seeds,
//! scenarios and drives (the dynamic environment), the benchmark suite,
//! figures, animations and the report of the paper's experiments.

pub mod animation;
pub mod drive;
pub mod experiment;
pub mod figure;
pub mod report;
pub mod scenario;
pub mod suite;
