//! `imitate net fit` and `imitate net predict` as a user runs them: the real binary, its
//! output, the file it writes and its exit code.

use crate::common::{fails_with, imitate, json};

use std::path::{Path, PathBuf};

use serde_json::Value;

fn path_str(path: &Path) -> &str {
    path.to_str().expect("temporary paths are UTF-8")
}

/// A file of examples of y = 1 + x₀ − x₁/2 over a small grid.
fn examples(dir: &Path) -> PathBuf {
    let path = dir.join("examples.jsonl");
    let lines: Vec<String> = (0..40)
        .map(|i| {
            let (x0, x1) = (f64::from(i % 5) / 4.0, f64::from(i / 5) / 7.0);
            format!("{{\"input\": [{x0}, {x1}], \"target\": {}}}", 1.0 + x0 - x1 / 2.0)
        })
        .collect();
    std::fs::write(&path, lines.join("\n") + "\n").expect("writable");
    path
}

#[test]
fn fit_then_predict_reports_the_same_error() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let data = examples(dir.path());
    let net = dir.path().join("net.json");
    let fitted = json(&[
        "net",
        "fit",
        "--data",
        path_str(&data),
        "--hidden",
        "4",
        "--max-epochs",
        "200",
        "--seed",
        "1",
        "--out",
        path_str(&net),
        "--json",
    ]);
    assert_eq!(fitted["model"], "mlp");
    assert_eq!(fitted["n_examples"], 40);
    assert!(fitted["epochs"].as_u64().is_some_and(|e| e <= 200));
    assert!(["max_epochs", "min_gradient", "goal"].contains(&fitted["stop_reason"].as_str().unwrap_or("")));
    assert!(fitted["wall_seconds"].as_f64().is_some());
    let mse = fitted["mse"].as_f64().expect("a number");
    assert!(mse < 1e-3, "{fitted}");

    let saved: Value = serde_json::from_str(&std::fs::read_to_string(&net).expect("saved")).expect("JSON");
    assert_eq!(saved["encoding_version"], 2);
    assert_eq!(saved["model"]["kind"], "mlp");
    assert_eq!(saved["model"]["n_hidden"], 4);

    let predicted =
        json(&["net", "predict", "--net", path_str(&net), "--data", path_str(&data), "--json", "--predictions"]);
    let predicted_mse = predicted["mse"].as_f64().expect("a number");
    assert!((predicted_mse - mse).abs() <= 1e-12 * (1.0 + mse), "{predicted} vs {fitted}");
    assert_eq!(predicted["predictions"].as_array().map(Vec::len), Some(40));

    let human = imitate(&["net", "predict", "--net", path_str(&net), "--data", path_str(&data)]);
    assert!(human.status.success());
    assert!(String::from_utf8_lossy(&human.stdout).starts_with("MSE "));
}

#[test]
fn the_same_seed_writes_the_same_file() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let data = examples(dir.path());
    for model in ["mlp", "rbf"] {
        let files: Vec<String> = ["a.json", "b.json"]
            .iter()
            .map(|name| {
                let net = dir.path().join(name);
                let args = [
                    "net",
                    "fit",
                    "--data",
                    path_str(&data),
                    "--model",
                    model,
                    "--hidden",
                    "5",
                    "--max-epochs",
                    "50",
                    "--seed",
                    "7",
                    "--out",
                    path_str(&net),
                ];
                let out = imitate(&args);
                assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
                let summary = String::from_utf8_lossy(&out.stdout).into_owned();
                assert!(summary.contains("training MSE") && summary.contains("stop reason"), "{summary}");
                std::fs::read_to_string(&net).expect("saved")
            })
            .collect();
        assert_eq!(files[0], files[1], "{model}");
    }
}

#[test]
fn bad_example_files_name_the_line_and_fail() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let net = dir.path().join("net.json");
    let cases = [
        ("malformed.jsonl", "{\"input\": [1, 2], \"target\": 1}\n{\"input\": [1, 2], \"target\": }\n", "line 2"),
        ("wrong_width.jsonl", "{\"input\": [1, 2], \"target\": 1}\n\n{\"input\": [1], \"target\": 1}\n", "line 3"),
        ("nan.jsonl", "{\"input\": [1, NaN], \"target\": 1}\n", "line 1"),
        ("infinite.jsonl", "{\"input\": [1, 2], \"target\": 1}\n{\"input\": [1, 2], \"target\": 1e400}\n", "line 2"),
        ("empty.jsonl", "", "empty"),
    ];
    for (name, text, message) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).expect("writable");
        fails_with(&["net", "fit", "--data", path_str(&path), "--out", path_str(&net)], message);
        fails_with(&["net", "fit", "--data", path_str(&path), "--out", path_str(&net)], name);
    }
    assert!(!net.exists(), "no network is written from bad data");
}

#[test]
fn predict_checks_the_network_and_the_width() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let data = examples(dir.path());
    let net = dir.path().join("net.json");
    json(&["net", "fit", "--data", path_str(&data), "--max-epochs", "5", "--out", path_str(&net), "--json"]);
    let narrow = dir.path().join("narrow.jsonl");
    std::fs::write(&narrow, "{\"input\": [1], \"target\": 1}\n").expect("writable");
    fails_with(
        &["net", "predict", "--net", path_str(&net), "--data", path_str(&narrow)],
        "line 1: the input has 1 number, but the network has 2",
    );

    let mut saved: Value = serde_json::from_str(&std::fs::read_to_string(&net).expect("saved")).expect("JSON");
    saved["encoding_version"] = Value::from(99);
    let old = dir.path().join("old.json");
    std::fs::write(&old, saved.to_string()).expect("writable");
    fails_with(&["net", "predict", "--net", path_str(&old), "--data", path_str(&data)], "encoding version 99");
    fails_with(
        &["net", "predict", "--net", path_str(&dir.path().join("missing.json")), "--data", path_str(&data)],
        "missing.json",
    );
}
