//! Group commit on SQLite: the writes of concurrent requests share one transaction and one
//! fsync.
//!
//! SQLite has one writer, and with `synchronous = FULL` every commit is an fsync. A request
//! that commits on its own therefore waits behind every other request's fsync. Here one
//! thread, the committer, owns a write connection: requests hand it their write as a job
//! ([`super::Database::transact`]); it takes every job waiting, begins one `BEGIN IMMEDIATE`
//! transaction, runs each job inside a savepoint of its own (a job that fails is rolled back
//! to its savepoint, and the others' writes stay), commits once, and only then answers each
//! job: a caller hears of its write only after the commit that holds it, and a commit that
//! fails fails every job of its group (nothing of them was written). While one group commits
//! the next one gathers, so a group is as large as the writes that arrived during the last
//! fsync: one alone when the service is quiet (no delay is added), dozens under load.
//!
//! The committer's connection is rusqlite's, in the committer's own thread, not one of
//! sqlx's: sqlx runs each SQLite connection in a worker thread of its own, so every
//! statement of a group was a round trip between two threads, and with 50 trainers the
//! committer spent 78-82 % of its time in its statements while using a fifth of a core
//! (`cargo bench --bench history`: waiting for the other thread to be scheduled, on two
//! cores busy planning). A job is a [`Writer`] future that never waits, run to its end the
//! first time it is polled.
//!
//! The committer and every other writer of the process ([`super::Database::write`]) take
//! turns through one fair queue (`Turn`), so that a job's final write waits its turn rather
//! than polling SQLite's busy handler while the committer writes group after group. Other
//! processes on the same file still meet SQLite's busy timeout, as before.

use std::future::Future;
use std::panic::AssertUnwindSafe;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll, Waker};

use tokio::sync::{Mutex, mpsc, oneshot};

use super::StorageError;
use super::writer::Writer;

/// A boxed future that borrows for `'a`: what a write job's closure returns.
pub type BoxFuture<'a, T> = Pin<Box<dyn Future<Output = T> + Send + 'a>>;

/// The process's queue of SQLite writers: held by a [`super::WriteTx`] while it lives, and by
/// the committer while it runs a group.
pub(crate) type Turn = Arc<Mutex<()>>;

/// The most jobs of one group: a bound on how long the write lock is held at a time.
const MAX_GROUP: usize = 256;

/// What a job did: whether its writes stay, and how to answer its caller once the group's
/// commit is known (an error message if it failed).
struct Ran {
    keep: bool,
    answer: Box<dyn FnOnce(Result<(), String>) + Send>,
}

type Job = Box<dyn FnOnce(&mut rusqlite::Connection) -> Ran + Send>;

/// What the committer's queue carries. A close comes in the same queue as the writes, so
/// the writes it commits before it ends are exactly those submitted before it.
enum Message {
    Write(Job),
    /// Commit what came before, close the connection, end, then answer.
    Close(oneshot::Sender<()>),
}

/// The handle requests submit their writes through.
#[derive(Debug, Clone)]
pub(crate) struct Committer {
    jobs: mpsc::UnboundedSender<Message>,
    /// Writes submitted so far.
    submitted: Arc<std::sync::atomic::AtomicU64>,
}

/// The observed size of the groups committed, for `/metrics` and the benchmarks.
#[derive(Debug, Default)]
pub struct GroupStats {
    /// Groups committed.
    pub groups: std::sync::atomic::AtomicU64,
    /// Jobs in them.
    pub jobs: std::sync::atomic::AtomicU64,
    /// Nanoseconds spent running the jobs (their statements, from `BEGIN` to the last one).
    pub running_ns: std::sync::atomic::AtomicU64,
    /// Nanoseconds spent in `COMMIT` (the fsyncs).
    pub commit_ns: std::sync::atomic::AtomicU64,
}

impl Committer {
    /// Starts the committer on a thread of its own, writing through a connection of its own
    /// to the SQLite database at `uri` (a SQLite URI, `file:...`), opened when the first
    /// write comes and again after a group that broke it.
    pub(crate) fn start(uri: String, turn: Turn, stats: Arc<GroupStats>) -> Result<Self, StorageError> {
        let (jobs, queue) = mpsc::unbounded_channel();
        std::thread::Builder::new()
            .name("sqlite-committer".to_owned())
            .spawn(move || run(queue, &uri, &turn, &stats))
            .map_err(|e| StorageError::GroupCommit(format!("cannot start the committer's thread: {e}")))?;
        Ok(Self { jobs, submitted: Arc::default() })
    }

    /// Commits every write submitted before, closes the committer's connection and ends its
    /// thread; a write submitted after is not run (refused, "the database is closed", once
    /// the thread has ended). Returns once that is done, at once if it already was.
    pub(crate) async fn close(&self) {
        let (done, wait) = oneshot::channel();
        if self.jobs.send(Message::Close(done)).is_ok() {
            let _ = wait.await;
        }
    }

    /// How many writes were submitted so far.
    #[cfg(test)]
    fn submitted(&self) -> u64 {
        self.submitted.load(std::sync::atomic::Ordering::SeqCst)
    }

    /// Runs `work` in the next group and answers once its group committed: `work`'s result
    /// if it succeeded and the group committed, its error if it failed (its writes rolled
    /// back to its savepoint), the commit's error if the group could not commit.
    pub(crate) async fn submit<T, E, F>(&self, work: F) -> Result<T, E>
    where
        T: Send + 'static,
        E: From<StorageError> + Send + 'static,
        F: for<'c> FnOnce(Writer<'c>) -> BoxFuture<'c, Result<T, E>> + Send + 'static,
    {
        let (send, receive) = oneshot::channel::<Result<T, E>>();
        let job: Job = Box::new(move |conn| {
            let result = match work(Writer::Sqlite(conn)).as_mut().poll(&mut Context::from_waker(Waker::noop())) {
                Poll::Ready(result) => result,
                // Its statements never wait: something else in it did, which the committer's
                // thread cannot wait for.
                Poll::Pending => Err(E::from(StorageError::GroupCommit(
                    "the write waited on something other than the database".to_owned(),
                ))),
            };
            let keep = result.is_ok();
            let answer = Box::new(move |committed: Result<(), String>| {
                let out = match (result, committed) {
                    (Ok(value), Ok(())) => Ok(value),
                    (Ok(_), Err(why)) => Err(E::from(StorageError::GroupCommit(why))),
                    (Err(error), _) => Err(error),
                };
                // The caller may have gone (its client disconnected): its write stands.
                let _ = send.send(out);
            });
            Ran { keep, answer }
        });
        self.submitted.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        if self.jobs.send(Message::Write(job)).is_err() {
            return Err(E::from(StorageError::GroupCommit("the database is closed".to_owned())));
        }
        match receive.await {
            Ok(out) => out,
            // The job panicked (its writes were rolled back) or the committer stopped.
            Err(_) => Err(E::from(StorageError::GroupCommit("the write was abandoned".to_owned()))),
        }
    }
}

/// The committer's connection, set as every connection of the pool is.
fn connect(uri: &str) -> Result<rusqlite::Connection, rusqlite::Error> {
    use rusqlite::OpenFlags;
    // The URI's `mode` says what the connection may do (SQLite refuses a mode the flags do
    // not allow, so the flags allow what any mode asks; the pool has created the file).
    let flags = OpenFlags::SQLITE_OPEN_READ_WRITE
        | OpenFlags::SQLITE_OPEN_CREATE
        | OpenFlags::SQLITE_OPEN_URI
        | OpenFlags::SQLITE_OPEN_NO_MUTEX;
    let conn = rusqlite::Connection::open_with_flags(uri, flags)?;
    conn.execute_batch(super::dialect::SQLITE_SETUP)?;
    Ok(conn)
}

fn run(mut queue: mpsc::UnboundedReceiver<Message>, uri: &str, turn: &Turn, stats: &GroupStats) {
    let mut conn: Option<rusqlite::Connection> = None;
    let mut batch: Vec<Job> = Vec::new();
    // Who asked the committer to close: answered once what came before it is committed.
    let mut closing: Option<oneshot::Sender<()>> = None;
    while closing.is_none() || !batch.is_empty() {
        if batch.is_empty() {
            match queue.blocking_recv() {
                Some(Message::Write(job)) => batch.push(job),
                Some(Message::Close(done)) => {
                    closing = Some(done);
                    continue;
                }
                None => break,
            }
        }
        let _turn = turn.blocking_lock();
        // What arrived while the last group committed, or while this one waited its turn.
        while closing.is_none() && batch.len() < MAX_GROUP {
            match queue.try_recv() {
                Ok(Message::Write(job)) => batch.push(job),
                Ok(Message::Close(done)) => closing = Some(done),
                Err(_) => break,
            }
        }
        if conn.is_none() {
            match connect(uri) {
                Ok(c) => conn = Some(c),
                Err(error) => {
                    fail_all(&mut batch, &error.to_string());
                    continue;
                }
            }
        }
        let Some(c) = conn.as_mut() else { continue };
        if !run_group(c, &mut batch, stats) {
            // The connection may be in any state: a fresh one for the next group.
            conn = None;
        }
    }
    // Later writes find the queue gone and are refused; one submitted after the close but
    // before this point is dropped unrun, which its caller hears as an abandoned write.
    queue.close();
    let mut late = 0;
    let mut answers: Vec<oneshot::Sender<()>> = closing.into_iter().collect();
    while let Ok(message) = queue.try_recv() {
        match message {
            Message::Write(_) => late += 1,
            Message::Close(done) => answers.push(done),
        }
    }
    if late > 0 {
        tracing::warn!(writes = late, "writes submitted while the database closed were not run");
    }
    if let Some(c) = conn {
        if let Err((_, error)) = c.close() {
            tracing::warn!(%error, "the committer's connection did not close cleanly");
        }
    }
    for done in answers {
        let _ = done.send(());
    }
}

/// Answers every job of `batch` with an error, without running it.
fn fail_all(batch: &mut Vec<Job>, why: &str) {
    tracing::error!(error = why, jobs = batch.len(), "a group of writes could not begin");
    // A job answers only once it has run; dropping it drops its answer, which its caller
    // hears as an abandoned write.
    batch.clear();
}

/// Runs the jobs of `batch` in one transaction and commits it. Jobs not run because the
/// transaction broke stay in `batch` for the next group. False if the connection should be
/// replaced.
fn run_group(conn: &mut rusqlite::Connection, batch: &mut Vec<Job>, stats: &GroupStats) -> bool {
    let started = std::time::Instant::now();
    if let Err(error) = conn.execute_batch("BEGIN IMMEDIATE") {
        let _ = conn.execute_batch("ROLLBACK");
        fail_all(batch, &error.to_string());
        return false;
    }
    let mut answers = Vec::with_capacity(batch.len());
    let mut broken: Option<String> = None;
    let mut jobs = std::mem::take(batch).into_iter();
    for job in jobs.by_ref() {
        if let Err(error) = conn.execute_batch("SAVEPOINT job") {
            broken = Some(error.to_string());
            // Not run: it goes to the next group with those after it.
            batch.push(job);
            break;
        }
        let close = match std::panic::catch_unwind(AssertUnwindSafe(|| job(&mut *conn))) {
            Ok(Ran { keep: true, answer }) => {
                answers.push(answer);
                "RELEASE job"
            }
            Ok(Ran { keep: false, answer }) => {
                // A failed job's answer (its error) does not wait for the commit.
                answer(Ok(()));
                "ROLLBACK TO job; RELEASE job"
            }
            Err(_) => {
                tracing::error!("a write job panicked; its writes are rolled back");
                "ROLLBACK TO job; RELEASE job"
            }
        };
        if let Err(error) = conn.execute_batch(close) {
            broken = Some(error.to_string());
            break;
        }
    }
    // The jobs not run yet go to the next group.
    batch.extend(jobs);
    let n = answers.len() as u64;
    let ran = started.elapsed();
    let committed = match broken {
        Some(why) => {
            let _ = conn.execute_batch("ROLLBACK");
            Err(why)
        }
        None => match conn.execute_batch("COMMIT") {
            Ok(()) => Ok(()),
            Err(error) => {
                let _ = conn.execute_batch("ROLLBACK");
                Err(error.to_string())
            }
        },
    };
    if let Err(why) = &committed {
        tracing::error!(error = %why, jobs = n, "a group of writes failed to commit");
    } else {
        stats.groups.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        stats.jobs.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
        let nanos = |d: std::time::Duration| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX);
        stats.running_ns.fetch_add(nanos(ran), std::sync::atomic::Ordering::Relaxed);
        stats.commit_ns.fetch_add(nanos(started.elapsed() - ran), std::sync::atomic::Ordering::Relaxed);
    }
    let ok = committed.is_ok();
    for answer in answers {
        answer(committed.clone());
    }
    ok
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    use sqlx::Row;

    use super::super::{Database, StorageError};

    /// Twelve writes submitted while another writer holds the turn form one group when it
    /// lets go. The fifth writes its row and then fails: its row is rolled back, it hears its
    /// own error, and the eleven others commit. Inside the group no caller has been answered
    /// and no row of it is visible to another connection (nothing is committed yet); each
    /// caller, once answered, finds its row on another connection: a write is answered only
    /// after the commit that holds it. (A failed write is answered at once: its error does
    /// not depend on the commit.)
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn a_group_commits_once_answers_after_its_commit_and_one_failing_write_fails_alone() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("group.db");
        let db = Database::open(&path.display().to_string()).await.expect("opens");
        sqlx::raw_sql("CREATE TABLE marks (id BIGINT PRIMARY KEY)").execute(db.pool()).await.expect("table");
        let (groups_before, ..) = db.group_stats().expect("SQLite groups its writes");
        // Another writer of the process holds the turn: the committer waits for it, and
        // every write below is queued meanwhile.
        let holder = db.write().await.expect("the turn");
        let answered = std::sync::Arc::new(AtomicUsize::new(0));
        let writes: Vec<_> = (0..12_i64)
            .map(|i| {
                let (db, answered) = (db.clone(), std::sync::Arc::clone(&answered));
                let path = path.clone();
                tokio::spawn(async move {
                    let seen_answered = std::sync::Arc::clone(&answered);
                    let result = db
                        .transact(move |mut writer| {
                            let (path, seen_answered) = (path.clone(), std::sync::Arc::clone(&seen_answered));
                            Box::pin(async move {
                                writer.execute("INSERT INTO marks (id) VALUES ($1)", &[i]).await?;
                                // Within the group: nothing committed (another connection
                                // sees no row), nobody answered.
                                let visible: i64 = rusqlite::Connection::open(&path)?.query_row(
                                    "SELECT COUNT(*) FROM marks",
                                    [],
                                    |r| r.get(0),
                                )?;
                                let answered_yet = seen_answered.load(Ordering::SeqCst);
                                if i == 4 {
                                    return Err(StorageError::Address("the fifth write fails".to_owned()));
                                }
                                Ok((visible, answered_yet))
                            })
                        })
                        .await;
                    if result.is_ok() {
                        answered.fetch_add(1, Ordering::SeqCst);
                    }
                    let after: Option<i64> = match &result {
                        Ok(_) => Some(
                            sqlx::query("SELECT COUNT(*) AS n FROM marks WHERE id = $1")
                                .bind(i)
                                .fetch_one(db.pool())
                                .await
                                .expect("read")
                                .get("n"),
                        ),
                        Err(_) => None,
                    };
                    (i, result.map_err(|e| e.to_string()), after)
                })
            })
            .collect();
        // Every write is queued before the turn is let go (the committer reads its queue
        // only then).
        let committer = db.sqlite.as_ref().map(|w| w.committer.clone()).expect("a committer");
        while committer.submitted() < 12 {
            tokio::task::yield_now().await;
        }
        holder.commit().await.expect("the turn let go");
        for write in writes {
            let (i, result, after) = write.await.expect("a write");
            if i == 4 {
                assert_eq!(result, Err("the fifth write fails".to_owned()));
                continue;
            }
            let (visible, answered_yet) = result.expect("the others commit");
            assert_eq!((visible, answered_yet), (0, 0), "write {i} saw a commit or an answer inside its group");
            assert_eq!(after, Some(1), "write {i} is on disk when answered");
        }
        let rows: Vec<i64> =
            sqlx::query_scalar("SELECT id FROM marks ORDER BY id").fetch_all(db.pool()).await.expect("read");
        assert_eq!(rows, [0, 1, 2, 3, 5, 6, 7, 8, 9, 10, 11], "the failed write's row is rolled back, no other");
        let (groups, ..) = db.group_stats().expect("stats");
        assert_eq!(groups - groups_before, 1, "one group, one commit");
    }

    /// Closing commits what was submitted before, then refuses: the writes queued behind
    /// another writer are on disk when `close` returns (read back from a fresh open), and
    /// a write after it is refused on every clone of the database.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn close_commits_what_was_queued_and_refuses_later_writes() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("close.db").display().to_string();
        let db = Database::open(&path).await.expect("opens");
        sqlx::raw_sql("CREATE TABLE marks (id BIGINT PRIMARY KEY)").execute(db.pool()).await.expect("table");
        let insert = |db: &Database, i: i64| {
            let db = db.clone();
            async move {
                db.transact(move |mut writer| {
                    Box::pin(async move {
                        writer.execute("INSERT INTO marks (id) VALUES ($1)", &[i]).await?;
                        Ok::<_, StorageError>(())
                    })
                })
                .await
            }
        };
        let holder = db.write().await.expect("the turn");
        let queued: Vec<_> = (0..3).map(|i| tokio::spawn(insert(&db, i))).collect();
        let committer = db.sqlite.as_ref().map(|w| w.committer.clone()).expect("a committer");
        while committer.submitted() < 3 {
            tokio::task::yield_now().await;
        }
        let closing = tokio::spawn({
            let db = db.clone();
            async move { db.close().await }
        });
        holder.commit().await.expect("the turn let go");
        closing.await.expect("closed");
        for write in queued {
            write.await.expect("a write").expect("queued before the close: committed");
        }
        let after = insert(&db.clone(), 9).await.expect_err("refused after the close");
        assert!(after.to_string().contains("closed"), "{after}");
        let reopened = Database::open(&path).await.expect("reopens");
        let rows: Vec<i64> =
            sqlx::query_scalar("SELECT id FROM marks ORDER BY id").fetch_all(reopened.pool()).await.expect("read");
        assert_eq!(rows, [0, 1, 2]);
        reopened.close().await;
    }
}
