//! `imitate net`: fit a distance network to examples and measure a stored network, printing
//! a human summary or, with `--json`, one JSON object.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

use serde_json::json;

use imitate::network::fit::{self, FitConfig};
use imitate::network::{
    Dataset, Differentiable, JsonlError, ModelKind, NetworkError, SavedNetwork, StopConditions, read_examples_file,
};

/// The error of an `imitate net` command: printed as `error: …` with a non-zero exit.
pub type NetError = Box<dyn std::error::Error + Send + Sync>;

/// The `imitate net` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum NetCommand {
    /// Fit a network to examples with scaled conjugate gradient and save it.
    Fit(FitArgs),
    /// The mean squared error of a saved network on examples.
    Predict(PredictArgs),
}

/// Which network to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelArg {
    /// Multilayer perceptron, one sigmoid hidden layer.
    Mlp,
    /// Radial-basis-function network with k-means centres.
    Rbf,
}

/// Arguments of `imitate net fit`.
#[derive(Debug, clap::Args)]
pub struct FitArgs {
    /// Examples, one `{"input": [numbers], "target": number}` object a line.
    #[arg(long, value_name = "FILE.jsonl")]
    pub data: PathBuf,
    /// Network kind.
    #[arg(long, value_enum, default_value_t = ModelArg::Mlp)]
    pub model: ModelArg,
    /// Hidden units (MLP) or centres (RBF).
    #[arg(long, default_value_t = 20)]
    pub hidden: usize,
    /// Stop after this many epochs.
    #[arg(long, default_value_t = 500)]
    pub max_epochs: u64,
    /// Stop after this many seconds of training.
    #[arg(long, value_name = "S")]
    pub max_seconds: Option<f64>,
    /// Stop once the training MSE is at most this.
    #[arg(long, value_name = "MSE", default_value_t = 0.0)]
    pub goal: f64,
    /// Stop once the gradient norm is at most this.
    #[arg(long, default_value_t = 1e-6)]
    pub min_gradient: f64,
    /// Seeds the initial weights (MLP) or k-means (RBF).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Where to save the network.
    #[arg(long, value_name = "NET.json")]
    pub out: PathBuf,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `imitate net predict`.
#[derive(Debug, clap::Args)]
pub struct PredictArgs {
    /// A network saved by `imitate net fit`.
    #[arg(long, value_name = "NET.json")]
    pub net: PathBuf,
    /// Examples of the network's input width, one object a line.
    #[arg(long, value_name = "FILE.jsonl")]
    pub data: PathBuf,
    /// Also print every example's prediction.
    #[arg(long)]
    pub predictions: bool,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs one `imitate net` subcommand.
pub fn run(command: NetCommand) -> Result<(), NetError> {
    match command {
        NetCommand::Fit(args) => run_fit(&args),
        NetCommand::Predict(args) => run_predict(&args),
    }
}

fn run_fit(args: &FitArgs) -> Result<(), NetError> {
    let max_time = args
        .max_seconds
        .map(|seconds| {
            Duration::try_from_secs_f64(seconds)
                .map_err(|_| format!("--max-seconds must be a non-negative number of seconds, got {seconds}"))
        })
        .transpose()?;
    let config = FitConfig {
        model: match args.model {
            ModelArg::Mlp => ModelKind::Mlp,
            ModelArg::Rbf => ModelKind::Rbf,
        },
        n_hidden: args.hidden,
        seed: args.seed,
        stop: StopConditions {
            max_epochs: args.max_epochs,
            max_time,
            goal: args.goal,
            min_gradient: args.min_gradient,
        },
        ..FitConfig::default()
    };
    let data = read_data(&args.data, None)?;
    let outcome = fit::fit(&data, &config)?;
    outcome.network.save(&args.out)?;

    let network = &outcome.network;
    let report = &outcome.report;
    let mut out = std::io::stdout().lock();
    if args.json {
        let summary = json!({
            "model": network.model().kind(),
            "n_inputs": data.n_inputs(),
            "n_hidden": network.model().n_hidden(),
            "n_examples": data.n_examples(),
            "mse": report.final_error,
            "initial_mse": report.initial_error,
            "epochs": report.epochs,
            "stop_reason": report.stop_reason,
            "wall_seconds": report.elapsed.as_secs_f64(),
            "out": args.out,
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&summary)?)?;
    } else {
        writeln!(
            out,
            "fitted {}: {} inputs, {} hidden units, {} examples",
            network.model().kind(),
            data.n_inputs(),
            network.model().n_hidden(),
            data.n_examples()
        )?;
        writeln!(out, "training MSE  {:.6e} (from {:.6e})", report.final_error, report.initial_error)?;
        writeln!(out, "epochs        {}", report.epochs)?;
        writeln!(out, "stop reason   {}", report.stop_reason)?;
        writeln!(out, "wall time     {:.3} s", report.elapsed.as_secs_f64())?;
        writeln!(out, "saved to      {}", args.out.display())?;
    }
    Ok(())
}

fn run_predict(args: &PredictArgs) -> Result<(), NetError> {
    let network = SavedNetwork::load(&args.net).map_err(|e| match e {
        NetworkError::Io { .. } => e.to_string(),
        _ => format!("{}: {e}", args.net.display()),
    })?;
    let data = read_data(&args.data, Some(network.model().n_inputs()))?;
    let outcome = fit::predict(&network, &data)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        let mut summary = json!({ "mse": outcome.mse, "n_examples": data.n_examples() });
        if args.predictions {
            summary["predictions"] = json!(outcome.predictions);
        }
        writeln!(out, "{}", serde_json::to_string_pretty(&summary)?)?;
    } else {
        writeln!(out, "MSE {:.6e} on {} examples", outcome.mse, data.n_examples())?;
        if args.predictions {
            writeln!(out, "{:>8}  {:>14}  {:>14}", "example", "prediction", "target")?;
            for (index, (prediction, target)) in outcome.predictions.iter().zip(&outcome.targets).enumerate() {
                writeln!(out, "{:>8}  {prediction:>14.6}  {target:>14.6}", index + 1)?;
            }
        }
    }
    Ok(())
}

/// Reads examples, naming the file in any error (the library's errors name the line).
fn read_data(path: &Path, expected_width: Option<usize>) -> Result<Dataset, NetError> {
    read_examples_file(path, expected_width).map_err(|e| match e {
        JsonlError::Open { .. } => e.into(),
        _ => format!("{}: {e}", path.display()).into(),
    })
}
