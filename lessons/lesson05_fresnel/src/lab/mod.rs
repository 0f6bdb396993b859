//! Lesson 05's instruments: `--table` prints the reflectance of one interface against the
//! angle (`table.rs`), `--chart` draws the curves, the approximations' errors and their cost
//! (`charts.rs`). They live here, with their flags, so that the tracer in `lib.rs` carries
//! none of them.

pub mod charts;
pub mod table;

use anyhow::Result;
use common::lesson::RunContext;
use common::switch::number_in;

use crate::Switches;

/// The flags of lesson 05's instruments.
#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct Lab {
    /// Instead of rendering, print R against the angle as CSV for a medium of index
    /// --ior (default: glass, 1.52) entered from vacuum
    #[arg(long)]
    pub table: bool,
    /// With --table: leaving the medium into vacuum instead of entering it
    #[arg(long, requires = "table")]
    pub from_inside: bool,
    /// With --table: degrees between rows, from 0.001 to 90 (at most 90,001 rows)
    #[arg(long, default_value_t = 1.0, requires = "table",
          value_parser = number_in(table::FINEST_STEP, 90.0f64))]
    pub step: f64,
    /// Instead of rendering, draw the Fresnel charts (curves, errors, cost against
    /// accuracy): three PNGs named after --out FILE.png, beside it, or in out/
    #[arg(long, conflicts_with = "table")]
    pub chart: bool,
}

impl common::lesson::Lab<Switches> for Lab {
    fn run(&self, switches: &Switches, context: &RunContext<'_>) -> Option<Result<()>> {
        if self.table {
            return Some(table::run_table(switches, self));
        }
        self.chart.then(|| charts::run_charts(switches, context))
    }
}
