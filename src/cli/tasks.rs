//! `imitate tasks`: the catalog.

use clap::{Args, ValueEnum};

use imitate::task::{Task, TaskSet, TaskSummary};

use super::{CliError, load_catalog, print_json};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SetChoice {
    Simple,
    Complex,
    EvalSimple,
    EvalComplex,
    EvalNew,
    EvalDecided,
    EvalGeneralise,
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
    /// List the catalog of this domain (docs/domains.md); default: the household's.
    #[arg(long)]
    domain: Option<std::path::PathBuf>,
    /// The catalog of `--domain`'s tasks; default: its companion `<name>-catalog.json`.
    #[arg(long, requires = "domain")]
    catalog: Option<std::path::PathBuf>,
}

pub fn run(args: &TasksArgs) -> Result<(), CliError> {
    let catalog = load_catalog(args.domain.as_deref(), args.catalog.as_deref())?;
    let wanted = match args.set {
        SetChoice::Simple => Some(TaskSet::Simple),
        SetChoice::Complex => Some(TaskSet::Complex),
        SetChoice::EvalSimple => Some(TaskSet::EvalSimple),
        SetChoice::EvalComplex => Some(TaskSet::EvalComplex),
        SetChoice::EvalNew => Some(TaskSet::EvalNew),
        SetChoice::EvalDecided => Some(TaskSet::EvalDecided),
        SetChoice::EvalGeneralise => Some(TaskSet::EvalGeneralise),
        SetChoice::All => None,
    };
    let tasks: Vec<&Task> = catalog.tasks().iter().filter(|t| wanted.is_none_or(|s| t.set == s)).collect();
    if args.json {
        let rows: Vec<TaskSummary> = tasks.iter().map(|t| TaskSummary::from(*t)).collect();
        return print_json(&rows);
    }
    say!("{:<38} {:<15} {:<22} {:>6}  objects (imitator's features)", "id", "set", "kind", "states");
    for t in &tasks {
        let objects: Vec<String> =
            t.environment.objects().iter().map(|o| format!("{} {}", o.name, o.features)).collect();
        say!(
            "{:<38} {:<15} {:<22} {:>6}  {}",
            t.id,
            t.set.name(),
            t.kind.name(),
            t.demonstration.len(),
            objects.join(", ")
        );
    }
    say!("{}", imitate::learning::report::counted(tasks.len(), "task"));
    Ok(())
}
