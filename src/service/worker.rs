//! The worker pool: tokio tasks that claim jobs from the database, keep their leases alive
//! while the work runs on blocking threads, and finish, retry or hand back each job.
//!
//! A job whose worker died is taken over once its lease runs out; that counts as a takeover,
//! not as a failed attempt (see [`crate::storage::jobs::claim`]). A practice job's worker
//! first finishes the episodes a dead predecessor planned and did not reward.
//!
//! Shutdown ([`WorkerPool::shutdown`]) stops claiming, lets running jobs finish within a
//! grace period (a practice job stops between episodes and goes back to the queue with its
//! progress), and hands back whatever is still running after that, so the next start takes
//! it up at once instead of waiting for the lease to expire.
//!
//! Every job run is timed, from its claim to its end, into the histogram
//! `imitate_job_duration_seconds` by kind and outcome (see [`run_leased`]): a practice job's
//! time includes the chain jobs it runs itself, which are also recorded on their own.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use tokio::task::JoinSet;

use super::Service;
use super::jobs::{self, JobContext, JobError};
use crate::storage::jobs::{self as job_store, JobKind};

/// How the pool works.
#[derive(Debug, Clone)]
pub struct WorkerConfig {
    /// How many jobs run at once.
    pub workers: usize,
    /// How long a claimed job stays a worker's without renewal.
    pub lease: Duration,
    /// How often an idle worker looks for work when nobody wakes it.
    pub poll: Duration,
    /// How long shutdown waits for running jobs.
    pub grace: Duration,
}

impl Default for WorkerConfig {
    fn default() -> Self {
        Self {
            workers: std::thread::available_parallelism().map(|n| n.get()).unwrap_or(2),
            lease: Duration::from_secs(30),
            poll: Duration::from_millis(500),
            grace: Duration::from_secs(20),
        }
    }
}

/// Running workers.
pub struct WorkerPool {
    stopping: Arc<AtomicBool>,
    wake: Arc<tokio::sync::Notify>,
    tasks: JoinSet<()>,
    /// (worker name, job it runs) of every busy worker.
    running: Arc<Mutex<Vec<(String, i64)>>>,
    service: Service,
    grace: Duration,
}

impl WorkerPool {
    /// Starts `config.workers` workers.
    pub fn start(service: Service, config: WorkerConfig) -> Self {
        let stopping = Arc::new(AtomicBool::new(false));
        let wake = Arc::new(tokio::sync::Notify::new());
        let running = Arc::new(Mutex::new(Vec::new()));
        let mut tasks = JoinSet::new();
        // Names unique to this process start, on this host: a restarted server must not take
        // its predecessor's leases for its own, nor one process another's (on one database).
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap_or_default();
        let host = host.trim();
        let host = if host.is_empty() { "host" } else { host };
        let prefix = format!("{host}-{}-{}", std::process::id(), crate::storage::now_ms());
        // No workers: a process that only serves requests, beside others that run the jobs.
        for n in 0..config.workers {
            let worker = Worker {
                name: format!("worker-{prefix}-{n}"),
                service: service.clone(),
                config: config.clone(),
                stopping: Arc::clone(&stopping),
                wake: Arc::clone(&wake),
                running: Arc::clone(&running),
            };
            tasks.spawn(worker.run());
        }
        tracing::info!(workers = config.workers, lease_ms = config.lease.as_millis() as u64, "worker pool started");
        Self { stopping, wake, tasks, running, service, grace: config.grace }
    }

    /// How many workers are running a job now.
    pub fn busy(&self) -> usize {
        self.running.lock().map(|r| r.len()).unwrap_or(0)
    }

    /// A handle that reports how many workers are busy.
    pub fn busy_gauge(&self) -> Arc<Mutex<Vec<(String, i64)>>> {
        Arc::clone(&self.running)
    }

    /// Stops claiming, waits for running jobs up to the grace period, hands back the rest.
    pub async fn shutdown(mut self) {
        self.stopping.store(true, Ordering::SeqCst);
        self.wake.notify_waiters();
        let all_done = async { while self.tasks.join_next().await.is_some() {} };
        if tokio::time::timeout(self.grace, all_done).await.is_err() {
            let running: Vec<(String, i64)> = self.running.lock().map(|r| r.clone()).unwrap_or_default();
            // By worker, not by job: a practice job's worker also holds the chain job it runs.
            for (worker, job) in running {
                match self.service.db().write().await {
                    Ok(mut tx) => {
                        let released = job_store::release_all_of(&mut tx, &worker).await.unwrap_or_default();
                        if tx.commit().await.is_ok() {
                            for job in released {
                                tracing::warn!(job, "handed back unfinished at shutdown");
                            }
                        }
                    }
                    Err(error) => tracing::error!(job, %error, "cannot hand the job back"),
                }
            }
            self.tasks.abort_all();
        }
        tracing::info!("worker pool stopped");
    }
}

struct Worker {
    name: String,
    service: Service,
    config: WorkerConfig,
    stopping: Arc<AtomicBool>,
    wake: Arc<tokio::sync::Notify>,
    running: Arc<Mutex<Vec<(String, i64)>>>,
}

impl Worker {
    async fn run(self) {
        let lease_ms = self.config.lease.as_millis() as i64;
        while !self.stopping.load(Ordering::SeqCst) {
            match self.claim(lease_ms).await {
                Ok(Some(job)) => self.work(job).await,
                Ok(None) => {
                    tokio::select! {
                        () = self.service.job_queued() => {}
                        () = self.wake.notified() => {}
                        () = tokio::time::sleep(self.config.poll) => {}
                    }
                }
                Err(error) => {
                    tracing::error!(worker = %self.name, %error, "cannot claim a job");
                    tokio::time::sleep(self.config.poll).await;
                }
            }
        }
    }

    async fn claim(&self, lease_ms: i64) -> Result<Option<job_store::JobRow>, crate::storage::StorageError> {
        let mut tx = self.service.db().write().await?;
        let job = job_store::claim(&mut tx, &self.name, lease_ms).await?;
        tx.commit().await?;
        Ok(job)
    }

    async fn work(&self, job: job_store::JobRow) {
        let (id, kind, attempts) = (job.id, job.kind, job.attempts);
        tracing::info!(
            worker = %self.name,
            job = id,
            kind = kind.as_str(),
            attempt = attempts,
            takeovers = job.takeovers,
            "job started"
        );
        if let Ok(mut r) = self.running.lock() {
            r.push((self.name.clone(), id));
        }
        let ctx = JobContext {
            service: self.service.clone(),
            job,
            worker: self.name.clone(),
            stopping: Arc::clone(&self.stopping),
            lease: self.config.lease,
        };
        let handler = tokio::spawn(async move {
            if ctx.job.kind == JobKind::Practice {
                // A worker killed between planning an episode and posting its reward left it
                // without one; the episodes after it go on from the job's progress.
                match ctx.service.finish_unrewarded_practice_episodes(ctx.job.id).await {
                    Ok(_) => {}
                    Err(error) => {
                        tracing::warn!(job = ctx.job.id, %error, "cannot finish the episodes left without a reward")
                    }
                }
            }
            jobs::run(&ctx).await
        });
        let work = async { handler.await.unwrap_or_else(|e| Err(JobError::Failed(format!("the job panicked: {e}")))) };
        run_leased(&self.service, &self.name, self.config.lease, (id, kind), attempts, work).await;
        if let Ok(mut r) = self.running.lock() {
            r.retain(|(_, j)| *j != id);
        }
    }
}

/// Runs `work`, the job `id` of `kind` a worker claimed (at attempt `attempts`), renewing its
/// lease every third of `lease` while it runs, and records how it ended: succeeded (the job
/// wrote that itself), handed back (shutdown), or failed with a backoff while attempts
/// remain; and how long it ran, in `imitate_job_duration_seconds{kind, outcome}` with
/// outcome `succeeded`, `failed`, `handed_back` or `lost_lease`.
pub(crate) async fn run_leased<F>(
    service: &Service,
    worker: &str,
    lease: Duration,
    (id, kind): (i64, JobKind),
    attempts: i64,
    work: F,
) where
    F: std::future::Future<Output = Result<(), JobError>>,
{
    let started = Instant::now();
    let lease_ms = lease.as_millis() as i64;
    tokio::pin!(work);
    let mut renew = tokio::time::interval(lease / 3);
    renew.tick().await;
    let outcome = loop {
        tokio::select! {
            done = &mut work => break done,
            _ = renew.tick() => {
                if !renew_lease(service, worker, id, lease_ms).await {
                    tracing::warn!(worker, job = id, "lease lost: the job's result will be discarded");
                }
            }
        }
    };
    // Timed before the end is recorded: the time the job took, not the bookkeeping after it.
    let took = started.elapsed();
    let ended = match outcome {
        Ok(()) => {
            tracing::info!(worker, job = id, "job succeeded");
            "succeeded"
        }
        Err(JobError::LostLease) => {
            tracing::warn!(worker, job = id, "job taken over by another worker");
            "lost_lease"
        }
        Err(JobError::Interrupted) => {
            record_end(service, worker, id, None).await;
            "handed_back"
        }
        Err(JobError::Failed(error)) => {
            tracing::warn!(worker, job = id, %error, "job failed");
            record_end(service, worker, id, Some((error, attempts))).await;
            "failed"
        }
    };
    metrics::histogram!("imitate_job_duration_seconds", "kind" => kind.as_str(), "outcome" => ended)
        .record(took.as_secs_f64());
}

/// Renews the lease; false only when the lease is known to be lost. A database error is
/// logged and retried at the next tick: if the lease runs out meanwhile, the job's final
/// write is refused, so nothing stale is committed.
async fn renew_lease(service: &Service, worker: &str, id: i64, lease_ms: i64) -> bool {
    let renewed = async {
        let mut tx = service.db().write().await?;
        let renewed = job_store::renew(&mut tx, id, worker, lease_ms).await?;
        tx.commit().await?;
        Ok::<_, crate::storage::StorageError>(renewed)
    };
    match renewed.await {
        Ok(renewed) => renewed,
        Err(error) => {
            tracing::warn!(worker, job = id, %error, "cannot renew the lease; retrying");
            true
        }
    }
}

/// Hands a job back (no error) or records a failure with exponential backoff.
async fn record_end(service: &Service, worker: &str, id: i64, failure: Option<(String, i64)>) {
    let result = async {
        let mut tx = service.db().write().await?;
        match &failure {
            None => job_store::release(&mut tx, id, worker).await?,
            Some((error, attempts)) => {
                let backoff = 1000i64 << (*attempts).clamp(0, 10);
                job_store::fail(&mut tx, id, worker, error, backoff).await?
            }
        };
        tx.commit().await?;
        Ok::<_, crate::storage::StorageError>(())
    };
    if let Err(error) = result.await {
        tracing::error!(job = id, %error, "cannot record the job's end");
    }
}
