//! The two schemas stay in step: every migration keeps the checksum it was released with (a
//! database that applied it refuses to start when its text changes, or silently misses what
//! an edit added), and the SQLite and PostgreSQL schemas after their last migrations have
//! the same tables, columns, types, defaults and constraints, compared in one normalised
//! form (`IMITATE_TEST_POSTGRES` names the server to compare with).

use std::collections::{BTreeMap, BTreeSet};

use sqlx::{Connection, Row};

/// Every migration as released: (version, SHA-384 of its text, which sqlx records in
/// `_sqlx_migrations` and compares at start-up). A new migration is added here once; an
/// applied one is never edited: write a new migration instead.
const SQLITE: &[(i64, &str)] = &[
    (1, "50c89587fc98088958cb906ee22bb77b9ba3e66cfba38ac4eb3243997d86cffc963c83ab9c9306fb777c2c2a015785b5"),
    (2, "7e92083e90cf553e89de5ebf9038a6a400c9da057f5b09124c9bf9d2f593a3f76775ecc87732f8d208e6e2cf6a875544"),
    (3, "0a77951e69239b20401ab7d0f47d3d2824cdd4870ef82b5cf18d17d4b4994a2df1b62f1cab3f94a673467a0cf6b2839c"),
    (4, "8a7a69e74f445c2749890f07accd9b386d41e35777334a5c5cb3a025227d6ed10dc5eda67c2702c4413bdcd68646c35a"),
    (5, "8821722cee0fc410ea6477e5eef6ad7179713add607374ab95714a2b1b4a8b292bd291db8febbff1333eda8c456dbd66"),
    (6, "ca4061ff87f6a7a73e17ac39309680260e63c4c98cbd7b7909e71a236123a77295e236feafdfca2e5029a3348a000973"),
    (7, "d47faa5ab578449c0b8a4558722ead6c24f13d3d6da2bd913d3578f87134bafd80e4983fdbcc91d7d2892fec6fbb4362"),
    (8, "5ae5cab648ebf196140efa202008c30d034c600239cf4096c14757285f2ce7bbe82fccf182ba94e463cf4e49e1ad8800"),
    (9, "c93d5d5e07d145cec80cceee12f5f5efb0e19ebb7b80aba707e1977c43dc6ff2d9663fb92120dfef40ae3ac2d1a17831"),
    (10, "50f845f1a90d25beeafe828c87f153ad082d21c8d227f3438175719fa2205a843ab521b6a1084af51aa9d0eb5b90a394"),
];

/// PostgreSQL's, likewise. 0001 was edited in place after it was first applied, twice (for
/// the history counters of 1f820ce and for `jobs.stalled_takeovers` of 45a8667): this is
/// its text as it stands today, recorded as released from here on. A database created from
/// an earlier text refuses to start ("migration 1 was previously applied but has been
/// modified"); none was deployed.
const POSTGRES: &[(i64, &str)] = &[
    (1, "6653b38d831fc9e0711e8afaced8358e16e35acdc85b8f7044fbaa4b4b0fa3538a8ec606ca09f1c405ed92f0a49c68ba"),
    (2, "e7e5e202f98b251e1a3d037214061ac84e3c6dd5bdd12dd228bab7e3d450d5b71c9337bb1facdd49c742df91a89ef271"),
    (3, "e8479dcb5dbbeb88adab2d17b25740d0d2b8391bf219d930351c481d69718382a07ddaa0e2579d7bacdc58eaf748695a"),
    (4, "b2bc53a8a2fc5466ba5f4f7441efbab32583341c7ee0b827151622deb944eb43a0e3dac62395e7a9e5d71025398fad2c"),
];

fn checksums(migrator: &sqlx::migrate::Migrator) -> Vec<(i64, String)> {
    migrator.iter().map(|m| (m.version, m.checksum.iter().map(|b| format!("{b:02x}")).collect::<String>())).collect()
}

fn recorded(list: &[(i64, &str)]) -> Vec<(i64, String)> {
    list.iter().map(|(v, sum)| (*v, (*sum).to_owned())).collect()
}

#[test]
fn every_migration_keeps_the_checksum_it_was_released_with() {
    assert_eq!(checksums(&sqlx::migrate!("./migrations/sqlite")), recorded(SQLITE), "migrations/sqlite");
    assert_eq!(checksums(&sqlx::migrate!("./migrations/postgres")), recorded(POSTGRES), "migrations/postgres");
}

/// One table in a form both backends reduce to.
#[derive(Debug, Default, PartialEq, Eq)]
struct Table {
    /// In order: name, type, whether NOT NULL, default ("identity" for a generated id).
    columns: Vec<(String, String, bool, Option<String>)>,
    primary_key: Vec<String>,
    /// (columns, referenced table, referenced columns).
    foreign_keys: BTreeSet<(Vec<String>, String, Vec<String>)>,
    /// The columns each CHECK constraint mentions: the expressions themselves are spelt
    /// differently (PostgreSQL rewrites `IN (…)` as `= ANY (ARRAY[…])`).
    checks: BTreeSet<Vec<String>>,
    /// Indexes made by CREATE INDEX: (name, columns, unique, partial).
    indexes: BTreeSet<(String, Vec<String>, bool, bool)>,
}

/// SQLite says `INTEGER` for the 64-bit rowid that PostgreSQL spells `BIGINT … IDENTITY`.
fn normal_type(declared: &str) -> String {
    match declared.to_ascii_lowercase().as_str() {
        "integer" | "bigint" | "int8" => "bigint".to_owned(),
        "double precision" | "float8" | "real" => "double precision".to_owned(),
        other => other.to_owned(),
    }
}

/// The columns of `columns` that the CHECK expressions in `sql` mention, one set each.
fn sqlite_checks(sql: &str, columns: &[String]) -> BTreeSet<Vec<String>> {
    let mut checks = BTreeSet::new();
    let upper = sql.to_ascii_uppercase();
    let mut from = 0;
    while let Some(at) = upper[from..].find("CHECK (").map(|i| i + from) {
        // The balanced parentheses after CHECK.
        let (mut depth, mut end) = (0, at);
        for (i, c) in sql[at..].char_indices() {
            match c {
                '(' => depth += 1,
                ')' => {
                    depth -= 1;
                    if depth == 0 {
                        end = at + i;
                        break;
                    }
                }
                _ => {}
            }
        }
        let expression = &sql[at..end];
        let words: BTreeSet<&str> =
            expression.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).filter(|w| !w.is_empty()).collect();
        let mut mentioned: Vec<String> = columns.iter().filter(|c| words.contains(c.as_str())).cloned().collect();
        mentioned.sort();
        checks.insert(mentioned);
        from = end.max(at + 1);
    }
    checks
}

async fn sqlite_schema(path: &std::path::Path) -> BTreeMap<String, Table> {
    let url = format!("sqlite://{}", path.display());
    let mut conn = sqlx::SqliteConnection::connect(&url).await.expect("the SQLite file opens");
    let tables: Vec<(String, String)> = sqlx::query_as(
        "SELECT name, sql FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'
         AND name <> '_sqlx_migrations' ORDER BY name",
    )
    .fetch_all(&mut conn)
    .await
    .expect("tables");
    let mut schema = BTreeMap::new();
    for (name, sql) in tables {
        let mut table = Table::default();
        let info = sqlx::query(&format!("PRAGMA table_info({name})")).fetch_all(&mut conn).await.expect("columns");
        let mut key: Vec<(i64, String)> = Vec::new();
        for c in &info {
            let (column, declared): (String, String) = (c.get("name"), c.get("type"));
            let pk: i64 = c.get("pk");
            if pk > 0 {
                key.push((pk, column.clone()));
            }
            let not_null = c.get::<i64, _>("notnull") == 1 || pk > 0;
            table.columns.push((column, normal_type(&declared), not_null, c.get("dflt_value")));
        }
        key.sort();
        table.primary_key = key.into_iter().map(|(_, c)| c).collect();
        if let [id] = table.primary_key.as_slice() {
            // INTEGER PRIMARY KEY is the rowid: generated, like an identity column.
            let column = table.columns.iter_mut().find(|c| &c.0 == id).expect("the key is a column");
            if column.1 == "bigint"
                && sql.to_ascii_uppercase().contains(&format!("{} INTEGER PRIMARY KEY", id.to_ascii_uppercase()))
            {
                column.3 = Some("identity".to_owned());
            }
        }
        let mut fks: BTreeMap<i64, (Vec<String>, String, Vec<String>)> = BTreeMap::new();
        for f in sqlx::query(&format!("PRAGMA foreign_key_list({name})")).fetch_all(&mut conn).await.expect("fks") {
            let entry = fks.entry(f.get("id")).or_insert_with(|| (Vec::new(), f.get("table"), Vec::new()));
            entry.0.push(f.get("from"));
            entry.2.push(f.get("to"));
        }
        table.foreign_keys = fks.into_values().collect();
        let names: Vec<String> = table.columns.iter().map(|c| c.0.clone()).collect();
        table.checks = sqlite_checks(&sql, &names);
        for i in sqlx::query(&format!("PRAGMA index_list({name})")).fetch_all(&mut conn).await.expect("indexes") {
            if i.get::<String, _>("origin") != "c" {
                continue;
            }
            let index: String = i.get("name");
            let columns = sqlx::query(&format!("PRAGMA index_info({index})"))
                .fetch_all(&mut conn)
                .await
                .expect("index columns")
                .iter()
                .map(|c| c.get::<String, _>("name"))
                .collect();
            table.indexes.insert((index, columns, i.get::<i64, _>("unique") == 1, i.get::<i64, _>("partial") == 1));
        }
        schema.insert(name, table);
    }
    schema
}

async fn postgres_schema(url: &str) -> BTreeMap<String, Table> {
    let mut conn = sqlx::PgConnection::connect(url).await.expect("the PostgreSQL database opens");
    let mut schema: BTreeMap<String, Table> = BTreeMap::new();
    let columns = sqlx::query(
        "SELECT table_name::text AS t, column_name::text AS c, data_type::text AS ty, is_nullable::text AS nullable,
                column_default::text AS def, is_identity::text AS identity
         FROM information_schema.columns
         WHERE table_schema = 'public' AND table_name <> '_sqlx_migrations'
         ORDER BY table_name, ordinal_position",
    )
    .fetch_all(&mut conn)
    .await
    .expect("columns");
    for c in columns {
        let table = schema.entry(c.get("t")).or_default();
        let default: Option<String> =
            if c.get::<String, _>("identity") == "YES" { Some("identity".to_owned()) } else { c.get("def") };
        table.columns.push((
            c.get("c"),
            normal_type(&c.get::<String, _>("ty")),
            c.get::<String, _>("nullable") == "NO",
            default,
        ));
    }
    let constraints = sqlx::query(
        "SELECT cl.relname::text AS t, c.contype::text AS kind,
                ARRAY(SELECT a.attname::text FROM unnest(c.conkey) WITH ORDINALITY k(n, i)
                      JOIN pg_attribute a ON a.attrelid = c.conrelid AND a.attnum = k.n ORDER BY k.i) AS cols,
                COALESCE((SELECT r.relname::text FROM pg_class r WHERE r.oid = c.confrelid), '') AS ref,
                ARRAY(SELECT a.attname::text FROM unnest(COALESCE(c.confkey, '{}'::smallint[])) WITH ORDINALITY k(n, i)
                      JOIN pg_attribute a ON a.attrelid = c.confrelid AND a.attnum = k.n ORDER BY k.i) AS ref_cols
         FROM pg_constraint c JOIN pg_class cl ON cl.oid = c.conrelid
         JOIN pg_namespace n ON n.oid = cl.relnamespace
         WHERE n.nspname = 'public' AND cl.relname <> '_sqlx_migrations'",
    )
    .fetch_all(&mut conn)
    .await
    .expect("constraints");
    for c in constraints {
        let table = schema.entry(c.get("t")).or_default();
        let cols: Vec<String> = c.get("cols");
        match c.get::<String, _>("kind").as_str() {
            "p" => table.primary_key = cols,
            "f" => {
                table.foreign_keys.insert((cols, c.get("ref"), c.get("ref_cols")));
            }
            "c" => {
                let mut cols = cols;
                cols.sort();
                table.checks.insert(cols);
            }
            // NOT NULL (PostgreSQL 18 lists it here too): compared with the columns.
            "n" => {}
            other => panic!("a constraint of kind {other} on {}: compare it too", c.get::<String, _>("t")),
        }
    }
    // Indexes that back no constraint, with their columns as PostgreSQL writes them.
    let indexes = sqlx::query(
        "SELECT t.relname::text AS t, i.relname::text AS name, x.indisunique AS is_unique,
                x.indpred IS NOT NULL AS partial,
                ARRAY(SELECT a.attname::text FROM unnest(x.indkey::smallint[]) WITH ORDINALITY k(n, o)
                      JOIN pg_attribute a ON a.attrelid = x.indrelid AND a.attnum = k.n ORDER BY k.o) AS cols
         FROM pg_index x JOIN pg_class i ON i.oid = x.indexrelid JOIN pg_class t ON t.oid = x.indrelid
         JOIN pg_namespace n ON n.oid = t.relnamespace
         WHERE n.nspname = 'public' AND t.relname <> '_sqlx_migrations'
           AND NOT EXISTS (SELECT 1 FROM pg_constraint c WHERE c.conindid = x.indexrelid)",
    )
    .fetch_all(&mut conn)
    .await
    .expect("indexes");
    for i in indexes {
        let table = schema.entry(i.get("t")).or_default();
        table.indexes.insert((i.get("name"), i.get("cols"), i.get("is_unique"), i.get("partial")));
    }
    schema
}

/// The schemas both migrations folders end in, compared table by table.
#[tokio::test]
#[ignore = "needs PostgreSQL: scripts/test runs it on a throwaway cluster (IMITATE_TEST_POSTGRES)"]
async fn the_sqlite_and_postgres_schemas_have_the_same_tables_columns_types_and_constraints() {
    let server =
        crate::common::service::postgres_server().expect("IMITATE_TEST_POSTGRES must name a PostgreSQL server");
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("imitate.db");
    imitate::storage::Database::open(path.to_str().expect("utf-8")).await.expect("SQLite migrates").close().await;
    let url = crate::common::service::new_postgres_database(&server, &format!("imitate_schema_{}", std::process::id()));
    imitate::storage::Database::open(&url).await.expect("PostgreSQL migrates").close().await;
    let (sqlite, postgres) = (sqlite_schema(&path).await, postgres_schema(&url).await);
    assert_eq!(sqlite.keys().collect::<Vec<_>>(), postgres.keys().collect::<Vec<_>>(), "the same tables");
    assert!(sqlite.len() >= 10, "{:?}", sqlite.keys());
    for (name, table) in &sqlite {
        assert_eq!(Some(table), postgres.get(name), "table {name}: SQLite (left) and PostgreSQL (right)");
    }
}
