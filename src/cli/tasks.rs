//! `imitate tasks`: the catalog.

use clap::{Args, ValueEnum};
use serde::Serialize;

use imitate::task::catalog::Catalog;
use imitate::task::{Task, TaskSet};
use imitate::world::ObjectSpec;

use super::{CliError, print_json};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SetChoice {
    Simple,
    Complex,
    EvalSimple,
    EvalComplex,
    EvalNew,
    All,
}

#[derive(Debug, Args)]
pub struct TasksArgs {
    /// Which set to list.
    #[arg(long, value_enum, default_value = "all")]
    set: SetChoice,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct TaskRow<'a> {
    id: &'a str,
    set: TaskSet,
    kind: imitate::task::TaskKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    case: Option<u8>,
    objects: &'a [ObjectSpec],
    demonstration_length: usize,
}

pub fn run(args: &TasksArgs) -> Result<(), CliError> {
    let catalog = Catalog::builtin();
    let wanted = match args.set {
        SetChoice::Simple => Some(TaskSet::Simple),
        SetChoice::Complex => Some(TaskSet::Complex),
        SetChoice::EvalSimple => Some(TaskSet::EvalSimple),
        SetChoice::EvalComplex => Some(TaskSet::EvalComplex),
        SetChoice::EvalNew => Some(TaskSet::EvalNew),
        SetChoice::All => None,
    };
    let tasks: Vec<&Task> = catalog.tasks().iter().filter(|t| wanted.is_none_or(|s| t.set == s)).collect();
    if args.json {
        let rows: Vec<TaskRow> = tasks
            .iter()
            .map(|t| TaskRow {
                id: &t.id,
                set: t.set,
                kind: t.kind,
                case: t.case,
                objects: t.environment.objects(),
                demonstration_length: t.demonstration.len(),
            })
            .collect();
        return print_json(&rows);
    }
    say!("{:<20} {:<13} {:<22} {:>6}  objects (imitator's features)", "id", "set", "kind", "states");
    for t in &tasks {
        let objects: Vec<String> =
            t.environment.objects().iter().map(|o| format!("{} {}", o.name, o.features)).collect();
        say!(
            "{:<20} {:<13} {:<22} {:>6}  {}",
            t.id,
            t.set.name(),
            t.kind.name(),
            t.demonstration.len(),
            objects.join(", ")
        );
    }
    say!("{} tasks", tasks.len());
    Ok(())
}
