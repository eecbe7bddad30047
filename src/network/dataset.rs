//! Training examples for a network: an input matrix with one example per row and a target
//! per example, and for mostly-zero inputs such as one-hot state-pair encodings a sparse view
//! of the same inputs ([`SparseInputs`]) that lets training skip the zeros.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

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
    /// An example's active inputs are out of order, repeated or past the input width.
    #[error("example {row} lists its active inputs out of order, twice, or past the {n_inputs} inputs")]
    BadActive {
        /// 0-based example index.
        row: usize,
        /// The input width.
        n_inputs: usize,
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
#[derive(Debug, Clone)]
pub struct Dataset {
    /// Unique to the examples built together (a clone keeps it, its examples being the
    /// same): a model that prepares a data set once for many epochs recognises it by this.
    id: u64,
    n_inputs: usize,
    /// The inputs as matrices, built when first asked for: a data set made from its active
    /// inputs ([`Dataset::from_active`]) trains on the sparse view alone, and its dense
    /// copies (two of 400 × 297 values in a learner's retraining) would be its largest memory.
    dense: OnceLock<DenseInputs>,
    /// The non-zero inputs, present only when fewer than a quarter of the inputs are non-zero:
    /// below that, skipping zeros beats a dense matrix product, and above it the view would
    /// only cost memory.
    sparse: Option<SparseInputs>,
    targets: DVector<f64>,
}

/// The inputs one row per example, and transposed, kept because every dense gradient needs
/// Xᵀ·δ and a matrix product with a stored transpose is several times faster than one that
/// transposes on the fly.
#[derive(Debug, Clone)]
struct DenseInputs {
    inputs: DMatrix<f64>,
    transposed: DMatrix<f64>,
}

/// The non-zero inputs of a data set twice over: by example for the forward pass, and by
/// input for the input-weight gradient, which sums over the examples in which an input is on.
///
/// State-pair encodings have a dozen or so ones in about 300 inputs, so a network that
/// visits only these does a tenth of the multiplications of a dense matrix product.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SparseInputs {
    by_row: SparseRows,
    by_column: SparseRows,
}

impl SparseInputs {
    /// The non-zero entries of `inputs` (whose transpose is `inputs_transposed`), or `None`
    /// when at least a quarter of them are non-zero.
    fn of_sparse(inputs: &DMatrix<f64>, inputs_transposed: &DMatrix<f64>) -> Option<Self> {
        let n_non_zero = inputs.iter().filter(|v| **v != 0.0).count();
        if 4 * n_non_zero >= inputs.len() {
            return None;
        }
        Some(Self { by_row: SparseRows::of(inputs), by_column: SparseRows::of(inputs_transposed) })
    }

    /// One entry list per example: the inputs that are non-zero in it.
    pub(crate) fn by_row(&self) -> &SparseRows {
        &self.by_row
    }

    /// One entry list per input: the examples in which it is non-zero, as row numbers.
    pub(crate) fn by_column(&self) -> &SparseRows {
        &self.by_column
    }
}

/// The non-zero entries of a matrix, row by row (compressed sparse rows).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SparseRows {
    /// Row i's entries are `row_starts[i]..row_starts[i + 1]` of `cols` and `vals`; one more
    /// entry than there are rows.
    row_starts: Vec<usize>,
    /// The column of each entry, ascending within a row, so that sums over a row's entries
    /// run in the same order as over the dense row.
    cols: Vec<usize>,
    vals: Vec<f64>,
    /// Whether every entry is exactly 1, as in one-hot encodings, so that products with the
    /// entries can be skipped without changing a bit.
    all_ones: bool,
}

impl SparseRows {
    /// Rows whose non-zero entries are all 1, at the columns `active` lists (ascending,
    /// without repeats), row by row.
    fn of_active(active: &[Vec<u32>]) -> Self {
        let mut row_starts = Vec::with_capacity(active.len() + 1);
        row_starts.push(0);
        let mut cols = Vec::with_capacity(active.iter().map(Vec::len).sum());
        for row in active {
            cols.extend(row.iter().map(|&c| c as usize));
            row_starts.push(cols.len());
        }
        let vals = vec![1.0; cols.len()];
        Self { row_starts, cols, vals, all_ones: true }
    }

    /// The same entries column by column, for `n_cols` columns: row `c` of the result lists
    /// the rows in which column `c` is non-zero, ascending, as the transpose's rows do.
    fn transposed(&self, n_cols: usize) -> Self {
        let mut counts = vec![0usize; n_cols + 1];
        for &c in &self.cols {
            counts[c + 1] += 1;
        }
        for c in 0..n_cols {
            counts[c + 1] += counts[c];
        }
        let row_starts = counts.clone();
        let mut next = counts;
        let mut cols = vec![0; self.cols.len()];
        let mut vals = vec![0.0; self.vals.len()];
        for (row, (row_cols, row_vals)) in self.rows().enumerate() {
            for (&c, &v) in row_cols.iter().zip(row_vals) {
                cols[next[c]] = row;
                vals[next[c]] = v;
                next[c] += 1;
            }
        }
        Self { row_starts, cols, vals, all_ones: self.all_ones }
    }

    /// The non-zero entries of `matrix`.
    #[expect(clippy::float_cmp, reason = "only exactly 1 leaves a product unchanged")]
    fn of(matrix: &DMatrix<f64>) -> Self {
        let mut row_starts = Vec::with_capacity(matrix.nrows() + 1);
        let (mut cols, mut vals) = (Vec::new(), Vec::new());
        row_starts.push(0);
        for row in matrix.row_iter() {
            for (col, &value) in row.iter().enumerate() {
                if value != 0.0 {
                    cols.push(col);
                    vals.push(value);
                }
            }
            row_starts.push(cols.len());
        }
        let all_ones = vals.iter().all(|v| *v == 1.0);
        Self { row_starts, cols, vals, all_ones }
    }

    /// Whether every non-zero entry is exactly 1.
    pub(crate) fn all_ones(&self) -> bool {
        self.all_ones
    }

    /// The number of rows.
    pub(crate) fn n_rows(&self) -> usize {
        self.row_starts.len() - 1
    }

    /// Each row's non-zero entries in row order: their columns, ascending, and their values.
    pub(crate) fn rows(&self) -> impl ExactSizeIterator<Item = (&[usize], &[f64])> {
        self.row_starts.windows(2).map(|bounds| (&self.cols[bounds[0]..bounds[1]], &self.vals[bounds[0]..bounds[1]]))
    }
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
        let sparse = SparseInputs::of_sparse(&inputs, &inputs_transposed);
        let n_inputs = inputs.ncols();
        let dense = OnceLock::from(DenseInputs { inputs, transposed: inputs_transposed });
        Ok(Self { id: next_id(), n_inputs, dense, sparse, targets })
    }

    /// Examples whose inputs are 0 or 1, each given by the columns that are 1 (ascending,
    /// without repeats, below `n_inputs`), and their targets: the same data set as the dense
    /// rows would give, built without them where it is sparse enough to train sparsely.
    pub fn from_active(n_inputs: usize, active: &[Vec<u32>], targets: &[f64]) -> Result<Self, DatasetError> {
        let well_formed =
            |row: &Vec<u32>| row.windows(2).all(|w| w[0] < w[1]) && row.last().is_none_or(|&c| (c as usize) < n_inputs);
        if let Some(row) = active.iter().position(|row| !well_formed(row)) {
            return Err(DatasetError::BadActive { row, n_inputs });
        }
        let n_non_zero: usize = active.iter().map(Vec::len).sum();
        if active.len() != targets.len()
            || targets.is_empty()
            || n_inputs == 0
            || 4 * n_non_zero >= active.len() * n_inputs
        {
            // Dense, refused or not sparse enough: exactly what the rows would give.
            let rows: Vec<Vec<f64>> = active
                .iter()
                .map(|row| {
                    let mut dense = vec![0.0; n_inputs];
                    row.iter().for_each(|&c| dense[c as usize] = 1.0);
                    dense
                })
                .collect();
            return Self::from_rows(&rows, targets);
        }
        if let Some(row) = targets.iter().position(|t| !t.is_finite()) {
            return Err(DatasetError::NonFinite { row });
        }
        let by_row = SparseRows::of_active(active);
        let by_column = by_row.transposed(n_inputs);
        let sparse = Some(SparseInputs { by_row, by_column });
        let targets = DVector::from_column_slice(targets);
        Ok(Self { id: next_id(), n_inputs, dense: OnceLock::new(), sparse, targets })
    }

    /// An identity shared only by clones of this data set: examples built again from the same
    /// rows get another.
    pub(crate) fn id(&self) -> u64 {
        self.id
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
        &self.dense().inputs
    }

    /// The inputs transposed: one column per example.
    pub fn inputs_transposed(&self) -> &DMatrix<f64> {
        &self.dense().transposed
    }

    fn dense(&self) -> &DenseInputs {
        self.dense.get_or_init(|| {
            let rows = self.sparse.as_ref().map(SparseInputs::by_row).expect("a data set without matrices is sparse");
            let mut inputs = DMatrix::zeros(self.n_examples(), self.n_inputs);
            for (row, (cols, vals)) in rows.rows().enumerate() {
                for (&col, &value) in cols.iter().zip(vals) {
                    inputs[(row, col)] = value;
                }
            }
            let transposed = inputs.transpose();
            DenseInputs { inputs, transposed }
        })
    }

    /// The non-zero inputs, when the inputs are sparse enough for that to pay (fewer than a
    /// quarter non-zero); `None` otherwise.
    pub(crate) fn sparse_inputs(&self) -> Option<&SparseInputs> {
        self.sparse.as_ref()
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
        self.n_inputs
    }

    /// The (population) variance of the targets: the MSE of always predicting their mean.
    pub fn target_variance(&self) -> f64 {
        let mean = self.targets.mean();
        self.targets.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / self.n_examples() as f64
    }

    /// The examples at these indices, in this order.
    pub fn select(&self, indices: &[usize]) -> Result<Self, DatasetError> {
        let inputs = self.inputs().select_rows(indices);
        let targets = self.targets.select_rows(indices);
        Self::new(inputs, targets)
    }
}

/// Data sets are equal when their examples are, whatever their identity.
impl PartialEq for Dataset {
    fn eq(&self, other: &Self) -> bool {
        self.inputs() == other.inputs() && self.targets == other.targets
    }
}

fn next_id() -> u64 {
    static NEXT_ID: AtomicU64 = AtomicU64::new(0);
    NEXT_ID.fetch_add(1, Ordering::Relaxed)
}

/// The mean squared error of predictions against targets (both the same length, not empty).
pub(crate) fn mean_squared_error(predictions: &DVector<f64>, targets: &DVector<f64>) -> f64 {
    (predictions - targets).norm_squared() / targets.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Active sets of `width` columns, `per_row` at most each, and their dense rows.
    fn active_rows(rng: &mut ChaCha8Rng, n: usize, width: usize, per_row: usize) -> (Vec<Vec<u32>>, Vec<Vec<f64>>) {
        let active: Vec<Vec<u32>> = (0..n)
            .map(|_| {
                let mut row: Vec<u32> =
                    (0..rng.random_range(0..=per_row)).map(|_| rng.random_range(0..width as u32)).collect();
                row.sort_unstable();
                row.dedup();
                row
            })
            .collect();
        let dense = active
            .iter()
            .map(|row| (0..width).map(|c| if row.contains(&(c as u32)) { 1.0 } else { 0.0 }).collect())
            .collect();
        (active, dense)
    }

    #[test]
    fn examples_from_their_active_inputs_are_those_of_their_dense_rows() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        // Sparse (a few ones in 40 inputs), and dense enough that no sparse view is kept.
        for per_row in [5, 30] {
            let (active, dense) = active_rows(&mut rng, 30, 40, per_row);
            let targets: Vec<f64> = (0..30).map(|i| f64::from(i) / 3.0).collect();
            let from_active = Dataset::from_active(40, &active, &targets).expect("valid");
            let from_rows = Dataset::from_rows(&dense, &targets).expect("valid");
            assert_eq!(from_active.sparse_inputs(), from_rows.sparse_inputs());
            assert_eq!(from_active.sparse_inputs().is_some(), per_row == 5);
            assert_eq!(from_active.n_inputs(), 40);
            // The matrices, built on demand from the sparse view, are the rows'.
            assert_eq!(from_active, from_rows);
            assert_eq!(from_active.inputs_transposed(), from_rows.inputs_transposed());
        }
        assert_eq!(
            Dataset::from_active(4, &[vec![0, 2], vec![3, 1]], &[0.0, 1.0]),
            Err(DatasetError::BadActive { row: 1, n_inputs: 4 })
        );
        assert_eq!(Dataset::from_active(4, &[vec![4]], &[0.0]), Err(DatasetError::BadActive { row: 0, n_inputs: 4 }));
        assert_eq!(Dataset::from_active(4, &[vec![1]], &[f64::NAN]), Err(DatasetError::NonFinite { row: 0 }));
    }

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

    #[test]
    fn sparse_view_lists_the_non_zero_entries_of_sparse_inputs_only() {
        let mut rows = vec![vec![0.0; 8]; 3];
        rows[0][2] = 1.0;
        rows[0][7] = -0.5;
        rows[2][0] = 3.0;
        let data = Dataset::from_rows(&rows, &[1.0, 2.0, 3.0]).expect("valid examples");
        let sparse = data.sparse_inputs().expect("3 of 24 entries are non-zero");
        let listed = |rows: &SparseRows| -> Vec<(Vec<usize>, Vec<f64>)> {
            rows.rows().map(|(cols, vals)| (cols.to_vec(), vals.to_vec())).collect()
        };
        assert_eq!(sparse.by_row().n_rows(), 3);
        assert!(!sparse.by_row().all_ones());
        assert_eq!(
            listed(sparse.by_row()),
            vec![(vec![2, 7], vec![1.0, -0.5]), (vec![], vec![]), (vec![0], vec![3.0])]
        );
        let mut by_column = vec![(vec![], vec![]); 8];
        by_column[0] = (vec![2], vec![3.0]);
        by_column[2] = (vec![0], vec![1.0]);
        by_column[7] = (vec![0], vec![-0.5]);
        assert_eq!(listed(sparse.by_column()), by_column);
        // A selection is a data set of its own, with its own view.
        let selected = data.select(&[2, 0]).expect("valid indices");
        let selected_rows: Vec<Vec<usize>> =
            selected.sparse_inputs().expect("still sparse").by_row().rows().map(|(cols, _)| cols.to_vec()).collect();
        assert_eq!(selected_rows, vec![vec![0], vec![2, 7]]);

        // Exactly a quarter non-zero is dense enough for the dense matrix product.
        let quarter = Dataset::from_rows(&[vec![1.0, 0.0, 0.0, 0.0]], &[0.0]).expect("valid examples");
        assert!(quarter.sparse_inputs().is_none());
        let below = Dataset::from_rows(&[vec![1.0, 0.0, 0.0, 0.0, 0.0]], &[0.0]).expect("valid examples");
        let one_hot = below.sparse_inputs().expect("one in five non-zero");
        assert!(one_hot.by_row().all_ones() && one_hot.by_column().all_ones());
    }
}
