//! Reading training examples from JSON Lines: one `{"input": [numbers], "target": number}`
//! object a line, as `imitate net fit` and `imitate net predict` take them.
//!
//! Every error names the 1-based line it is about. Blank lines are skipped (they still count
//! for line numbers); other fields in an object are ignored.

use std::fmt;
use std::io::BufRead;
use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use serde::Deserialize;

use super::dataset::{Dataset, DatasetError};

/// What a row's width was compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WidthReference {
    /// The first example in the file.
    FirstExample,
    /// The network the examples are for.
    Network,
}

impl fmt::Display for WidthReference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            WidthReference::FirstExample => "the first example",
            WidthReference::Network => "the network",
        })
    }
}

/// Why a file of examples was refused.
#[derive(Debug, thiserror::Error)]
pub enum JsonlError {
    /// The file could not be opened.
    #[error("cannot open {}: {source}", path.display())]
    Open {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Reading failed part way.
    #[error("line {line}: cannot read: {source}")]
    Read {
        /// 1-based line number.
        line: usize,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A line is not an `{"input": [...], "target": x}` object.
    #[error("line {line}: {message}")]
    Malformed {
        /// 1-based line number.
        line: usize,
        /// What the JSON parser said.
        message: String,
    },
    /// A line has an empty input.
    #[error("line {line}: the input is empty")]
    NoInputs {
        /// 1-based line number.
        line: usize,
    },
    /// A line's input has another width than the reference.
    #[error("line {line}: the input has {found} number{}, but {reference} has {expected}", if *found == 1 { "" } else { "s" })]
    WrongWidth {
        /// 1-based line number.
        line: usize,
        /// The width expected.
        expected: usize,
        /// The width found.
        found: usize,
        /// What set the expected width.
        reference: WidthReference,
    },
    /// A line holds a NaN or infinite number.
    #[error("line {line}: {field} is not a finite number")]
    NonFinite {
        /// 1-based line number.
        line: usize,
        /// `target` or `input[i]`.
        field: String,
    },
    /// The file holds no examples.
    #[error("no examples: the file is empty")]
    Empty,
    /// The examples do not form a data set.
    #[error(transparent)]
    Dataset(#[from] DatasetError),
}

#[derive(Deserialize)]
struct Example {
    input: Vec<f64>,
    target: f64,
}

/// Reads examples from JSON Lines.
///
/// Every row must have the width of the first, or `expected_width` when given (the width of
/// the network the examples are for).
pub fn read_examples<R: BufRead>(reader: R, expected_width: Option<usize>) -> Result<Dataset, JsonlError> {
    let mut width = expected_width.map(|w| (w, WidthReference::Network));
    let mut values = Vec::new();
    let mut targets = Vec::new();
    for (index, text) in reader.lines().enumerate() {
        let line = index + 1;
        let text = text.map_err(|source| JsonlError::Read { line, source })?;
        if text.trim().is_empty() {
            continue;
        }
        let example: Example =
            serde_json::from_str(&text).map_err(|e| JsonlError::Malformed { line, message: e.to_string() })?;
        check_example(line, &example, &mut width)?;
        values.extend_from_slice(&example.input);
        targets.push(example.target);
    }
    if targets.is_empty() {
        return Err(JsonlError::Empty);
    }
    let n_inputs = values.len() / targets.len();
    let inputs = DMatrix::from_row_slice(targets.len(), n_inputs, &values);
    Ok(Dataset::new(inputs, DVector::from_vec(targets))?)
}

/// Reads examples from a JSON Lines file; see [`read_examples`].
pub fn read_examples_file(path: &Path, expected_width: Option<usize>) -> Result<Dataset, JsonlError> {
    let file = std::fs::File::open(path).map_err(|source| JsonlError::Open { path: path.to_owned(), source })?;
    read_examples(std::io::BufReader::new(file), expected_width)
}

fn check_example(
    line: usize,
    example: &Example,
    width: &mut Option<(usize, WidthReference)>,
) -> Result<(), JsonlError> {
    if example.input.is_empty() {
        return Err(JsonlError::NoInputs { line });
    }
    let (expected, reference) = *width.get_or_insert((example.input.len(), WidthReference::FirstExample));
    if example.input.len() != expected {
        return Err(JsonlError::WrongWidth { line, expected, found: example.input.len(), reference });
    }
    // serde_json already refuses NaN and out-of-range literals; this keeps the guarantee if
    // the parser or its settings ever change.
    if !example.target.is_finite() {
        return Err(JsonlError::NonFinite { line, field: "target".to_owned() });
    }
    if let Some(i) = example.input.iter().position(|v| !v.is_finite()) {
        return Err(JsonlError::NonFinite { line, field: format!("input[{i}]") });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Dataset, JsonlError> {
        read_examples(text.as_bytes(), None)
    }

    #[test]
    fn reads_examples_and_skips_blank_lines() {
        let data = read("{\"input\": [1, 2], \"target\": 0.5}\n\n{\"input\": [3, 4.5], \"target\": 1, \"id\": 7}\n")
            .expect("valid examples");
        assert_eq!(data.n_examples(), 2);
        assert_eq!(data.n_inputs(), 2);
        assert_eq!(data.inputs().row(1).iter().copied().collect::<Vec<_>>(), vec![3.0, 4.5]);
        assert_eq!(data.targets().as_slice(), &[0.5, 1.0]);
    }

    #[test]
    fn malformed_lines_are_named() {
        let error = read("{\"input\": [1], \"target\": 0}\n{\"input\": [1], \"target\": }\n").expect_err("malformed");
        assert!(matches!(error, JsonlError::Malformed { line: 2, .. }), "{error}");
        assert!(error.to_string().starts_with("line 2: "), "{error}");
        let missing = read("{\"input\": [1]}\n").expect_err("no target");
        assert!(matches!(missing, JsonlError::Malformed { line: 1, .. }), "{missing}");
    }

    #[test]
    fn rows_of_the_wrong_width_are_named() {
        let error = read("{\"input\": [1, 2], \"target\": 0}\n\n{\"input\": [1], \"target\": 0}\n").expect_err("width");
        assert!(
            matches!(
                error,
                JsonlError::WrongWidth { line: 3, expected: 2, found: 1, reference: WidthReference::FirstExample }
            ),
            "{error}"
        );
        let network = read_examples("{\"input\": [1, 2], \"target\": 0}\n".as_bytes(), Some(3)).expect_err("width");
        assert_eq!(network.to_string(), "line 1: the input has 2 numbers, but the network has 3");
        assert!(matches!(read("{\"input\": [], \"target\": 0}\n"), Err(JsonlError::NoInputs { line: 1 })));
    }

    #[test]
    fn non_finite_values_are_named() {
        // serde_json refuses these literals itself, as malformed JSON on the right line.
        assert!(matches!(read("{\"input\": [NaN], \"target\": 0}\n"), Err(JsonlError::Malformed { line: 1, .. })));
        assert!(matches!(read("{\"input\": [1], \"target\": 1e999}\n"), Err(JsonlError::Malformed { line: 1, .. })));
        // The check behind the parser.
        let mut width = None;
        let nan_input = Example { input: vec![1.0, f64::NAN], target: 0.0 };
        let error = check_example(4, &nan_input, &mut width).expect_err("NaN");
        assert_eq!(error.to_string(), "line 4: input[1] is not a finite number");
        let infinite_target = Example { input: vec![1.0, 2.0], target: f64::INFINITY };
        let error = check_example(5, &infinite_target, &mut width).expect_err("infinite");
        assert_eq!(error.to_string(), "line 5: target is not a finite number");
    }

    #[test]
    fn an_empty_file_is_an_error() {
        assert!(matches!(read(""), Err(JsonlError::Empty)));
        assert!(matches!(read("\n  \n"), Err(JsonlError::Empty)));
        assert!(matches!(read_examples("".as_bytes(), Some(3)), Err(JsonlError::Empty)));
    }
}
