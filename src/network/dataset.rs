//! Training examples for a network: an input matrix with one example per row and a target
//! per example.

use nalgebra::{DMatrix, DVector};

/// Why a set of examples was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DatasetError {
    /// There are no examples.
    #[error("the data set has no examples")]
    Empty,
    /// The examples have no input columns.
    #[error("the examples have no inputs")]
    NoInputs,
    /// Inputs and targets disagree on the number of examples.
    #[error("{inputs} input rows but {targets} targets")]
    RowCount {
        /// Rows of the input matrix.
        inputs: usize,
        /// Length of the target vector.
        targets: usize,
    },
    /// Rows disagree on the number of inputs.
    #[error("example {row} has {found} inputs, expected {expected}")]
    RowWidth {
        /// 0-based example index.
        row: usize,
        /// Width of the first example.
        expected: usize,
        /// Width of this example.
        found: usize,
    },
    /// An input or target is NaN or infinite.
    #[error("example {row} contains a NaN or infinite value")]
    NonFinite {
        /// 0-based example index.
        row: usize,
    },
}

/// Examples for supervised training: `inputs` has one row per example, `targets` one entry.
///
/// Invariant: at least one example, at least one input, every value finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    inputs: DMatrix<f64>,
    /// `inputs` transposed, kept because every gradient needs Xᵀ·δ and a matrix product with
    /// a stored transpose is several times faster than one that transposes on the fly.
    inputs_transposed: DMatrix<f64>,
    targets: DVector<f64>,
}

impl Dataset {
    /// Examples from an input matrix (rows = examples) and their targets.
    pub fn new(inputs: DMatrix<f64>, targets: DVector<f64>) -> Result<Self, DatasetError> {
        if inputs.nrows() != targets.len() {
            return Err(DatasetError::RowCount { inputs: inputs.nrows(), targets: targets.len() });
        }
        if targets.is_empty() {
            return Err(DatasetError::Empty);
        }
        if inputs.ncols() == 0 {
            return Err(DatasetError::NoInputs);
        }
        for (row, target) in targets.iter().enumerate() {
            if !target.is_finite() || inputs.row(row).iter().any(|v| !v.is_finite()) {
                return Err(DatasetError::NonFinite { row });
            }
        }
        let inputs_transposed = inputs.transpose();
        Ok(Self { inputs, inputs_transposed, targets })
    }

    /// Examples from rows of inputs and their targets.
    pub fn from_rows(rows: &[Vec<f64>], targets: &[f64]) -> Result<Self, DatasetError> {
        let n_inputs = rows.first().map_or(0, Vec::len);
        if let Some((row, found)) = rows.iter().map(Vec::len).enumerate().find(|(_, len)| *len != n_inputs) {
            return Err(DatasetError::RowWidth { row, expected: n_inputs, found });
        }
        let inputs = DMatrix::from_fn(rows.len(), n_inputs, |row, col| rows[row][col]);
        Self::new(inputs, DVector::from_column_slice(targets))
    }

    /// The inputs, one row per example.
    pub fn inputs(&self) -> &DMatrix<f64> {
        &self.inputs
    }

    /// The inputs transposed: one column per example.
    pub fn inputs_transposed(&self) -> &DMatrix<f64> {
        &self.inputs_transposed
    }

    /// The targets, one per example.
    pub fn targets(&self) -> &DVector<f64> {
        &self.targets
    }

    /// The number of examples.
    pub fn n_examples(&self) -> usize {
        self.targets.len()
    }

    /// The number of inputs per example.
    pub fn n_inputs(&self) -> usize {
        self.inputs.ncols()
    }

    /// The (population) variance of the targets: the MSE of always predicting their mean.
    pub fn target_variance(&self) -> f64 {
        let mean = self.targets.mean();
        self.targets.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / self.n_examples() as f64
    }

    /// The examples at these indices, in this order.
    pub fn select(&self, indices: &[usize]) -> Result<Self, DatasetError> {
        let inputs = self.inputs.select_rows(indices);
        let targets = self.targets.select_rows(indices);
        Self::new(inputs, targets)
    }
}

/// The mean squared error of predictions against targets (both the same length, not empty).
pub(crate) fn mean_squared_error(predictions: &DVector<f64>, targets: &DVector<f64>) -> f64 {
    (predictions - targets).norm_squared() / targets.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_empty_mismatched_and_non_finite_examples() {
        assert_eq!(Dataset::from_rows(&[], &[]), Err(DatasetError::Empty));
        assert_eq!(
            Dataset::from_rows(&[vec![1.0], vec![1.0, 2.0]], &[0.0, 0.0]),
            Err(DatasetError::RowWidth { row: 1, expected: 1, found: 2 })
        );
        assert_eq!(
            Dataset::from_rows(&[vec![1.0]], &[0.0, 1.0]),
            Err(DatasetError::RowCount { inputs: 1, targets: 2 })
        );
        assert_eq!(
            Dataset::from_rows(&[vec![1.0], vec![f64::NAN]], &[0.0, 1.0]),
            Err(DatasetError::NonFinite { row: 1 })
        );
        assert_eq!(Dataset::from_rows(&[vec![1.0]], &[f64::INFINITY]), Err(DatasetError::NonFinite { row: 0 }));
        assert_eq!(Dataset::from_rows(&[vec![]], &[1.0]), Err(DatasetError::NoInputs));
    }

    #[test]
    fn variance_is_the_error_of_the_mean() {
        let data = Dataset::from_rows(&[vec![0.0], vec![0.0], vec![0.0], vec![0.0]], &[1.0, 2.0, 3.0, 4.0])
            .expect("valid examples");
        assert!((data.target_variance() - 1.25).abs() < 1e-12);
        let selected = data.select(&[3, 0]).expect("valid indices");
        assert_eq!(selected.targets().as_slice(), &[4.0, 1.0]);
    }
}
