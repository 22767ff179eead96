//! Layers 5 to 8: what is built from runs. Experiments over seeds,
//! scenarios and drives (the dynamic environment), the benchmark suite,
//! figures and the report of the paper's experiments.

pub mod drive;
pub mod experiment;
pub mod figure;
pub mod report;
pub mod scenario;
pub mod suite;
