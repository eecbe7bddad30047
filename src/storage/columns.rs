//! A row's columns read by name, alike from sqlx's rows (every read, and every write on
//! PostgreSQL) and from rusqlite's (the SQLite committer's writes, see [`super::group`]):
//! each table's row is decoded by one function, whichever connection read it.

use sqlx::Row;
use sqlx::any::AnyRow;

use super::StorageError;

/// A row whose columns are read by name.
pub(crate) trait Columns {
    /// An INTEGER column.
    fn int(&self, name: &str) -> Result<i64, StorageError>;
    /// An INTEGER column that may be NULL.
    fn opt_int(&self, name: &str) -> Result<Option<i64>, StorageError>;
    /// A REAL column.
    fn float(&self, name: &str) -> Result<f64, StorageError>;
    /// A REAL column that may be NULL.
    fn opt_float(&self, name: &str) -> Result<Option<f64>, StorageError>;
    /// A TEXT column.
    fn text(&self, name: &str) -> Result<&str, StorageError>;
    /// A TEXT column that may be NULL.
    fn opt_text(&self, name: &str) -> Result<Option<&str>, StorageError>;
}

impl Columns for AnyRow {
    fn int(&self, name: &str) -> Result<i64, StorageError> {
        Ok(self.try_get(name)?)
    }

    fn opt_int(&self, name: &str) -> Result<Option<i64>, StorageError> {
        Ok(self.try_get(name)?)
    }

    fn float(&self, name: &str) -> Result<f64, StorageError> {
        Ok(self.try_get(name)?)
    }

    fn opt_float(&self, name: &str) -> Result<Option<f64>, StorageError> {
        Ok(self.try_get(name)?)
    }

    fn text(&self, name: &str) -> Result<&str, StorageError> {
        Ok(self.try_get(name)?)
    }

    fn opt_text(&self, name: &str) -> Result<Option<&str>, StorageError> {
        Ok(self.try_get(name)?)
    }
}

impl Columns for rusqlite::Row<'_> {
    fn int(&self, name: &str) -> Result<i64, StorageError> {
        Ok(self.get(name)?)
    }

    fn opt_int(&self, name: &str) -> Result<Option<i64>, StorageError> {
        Ok(self.get(name)?)
    }

    fn float(&self, name: &str) -> Result<f64, StorageError> {
        Ok(self.get(name)?)
    }

    fn opt_float(&self, name: &str) -> Result<Option<f64>, StorageError> {
        Ok(self.get(name)?)
    }

    fn text(&self, name: &str) -> Result<&str, StorageError> {
        self.opt_text(name)?.ok_or_else(|| {
            StorageError::Sqlite(rusqlite::Error::InvalidColumnType(0, name.to_owned(), rusqlite::types::Type::Null))
        })
    }

    fn opt_text(&self, name: &str) -> Result<Option<&str>, StorageError> {
        let value = self.get_ref(name)?;
        value.as_str_or_null().map_err(|e| {
            StorageError::Sqlite(rusqlite::Error::FromSqlConversionFailure(0, value.data_type(), Box::new(e)))
        })
    }
}
