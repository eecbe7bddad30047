//! Placeholder: being written (kill -9 soak of one process of three on PostgreSQL).
fn main() {}
