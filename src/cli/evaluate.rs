//! `imitate evaluate`: a distance function on the report's evaluation groups.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use imitate::evaluate::{GroupSummary, evaluate_tasks};
use imitate::planner::PlannerConfig;
use imitate::task::catalog::Catalog;

use super::{CliError, DistanceArgs, load_agent, print_json};

#[derive(Debug, Args)]
pub struct EvaluateArgs {
    #[command(flatten)]
    distance: DistanceArgs,
    /// Which case of Tables 5.1/5.2 the `new` group tests (1 is the original's TESTING set).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=3))]
    case: u8,
    /// The agent (JSON); default: the report's imitator.
    #[arg(long)]
    agent: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct EvaluateReport<'a> {
    distance: &'a str,
    case: u8,
    groups: BTreeMap<&'static str, GroupSummary>,
}

pub fn run(args: &EvaluateArgs) -> Result<(), CliError> {
    let catalog = Catalog::builtin();
    let agent = load_agent(args.agent.as_deref())?;
    let distance = args.distance.build()?;
    let mut groups = BTreeMap::new();
    for group in imitate::evaluate::Group::ALL {
        let summary =
            evaluate_tasks(&group.tasks(catalog, args.case), &agent, distance.as_ref(), &PlannerConfig::default())?;
        groups.insert(group.name(), summary);
    }
    let report = EvaluateReport { distance: distance.name(), case: args.case, groups };
    if args.json {
        return print_json(&report);
    }
    say!("distance {}, case {}", report.distance, report.case);
    say!("{:<8} {:>3}  {:>16}  {:>7}  {:>14}", "group", "n", "reward ± std", "best", "reward/best");
    for group in imitate::evaluate::Group::ALL {
        let g = &report.groups[group.name()];
        say!(
            "{:<8} {:>3}  {:>7.2} ± {:>6.2}  {:>7.2}  {:>5.2} ± {:>5.2}",
            group.name(),
            g.n,
            g.mean,
            g.std,
            g.best,
            g.normalized_mean,
            g.normalized_std
        );
    }
    Ok(())
}
