//! Lesson 06's instruments: `--chart` measures image error, time and rays per camera ray
//! against the depth limit, and what `--min-weight` buys instead (`charts.rs`). It lives here,
//! with its flag, so that the tracer in `lib.rs` carries none of it.

pub mod charts;

use anyhow::Result;
use common::lesson::RunContext;

use crate::Switches;

/// The flags of lesson 06's instruments.
#[derive(clap::Args, Clone, Debug, Default, PartialEq, Eq)]
pub struct Lab {
    /// Instead of rendering, measure image error, time and rays per pixel against depth
    /// 0 to 16 (and for some --min-weight values), print them as CSV and draw them: a PNG
    /// named after --out FILE.png, beside it, or in out/
    #[arg(long)]
    pub chart: bool,
}

impl common::lesson::Lab<Switches> for Lab {
    fn run(&self, switches: &Switches, context: &RunContext<'_>) -> Option<Result<()>> {
        self.chart.then(|| charts::run_charts(switches, context))
    }
}
