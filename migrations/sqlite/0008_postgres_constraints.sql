-- The SQLite schema in step with PostgreSQL's (tests/integration/schema.rs compares the
-- two): the jobs table's CHECK constraints, which PostgreSQL has had from its first
-- migration (a kind and a status the service knows; a lease exactly while running), and the
-- two indexes it has that SQLite lacked: catalog tasks by catalog id (the find-or-insert of
-- a practice request) and jobs by lease owner (a worker's hand-back at shutdown). SQLite
-- cannot add a constraint to a table, so jobs is made anew and its rows copied (ids kept);
-- no other table references it.
CREATE TABLE jobs_new (
    id INTEGER PRIMARY KEY,
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    kind TEXT NOT NULL CHECK (kind IN ('derivation', 'retraining', 'practice')),
    subject TEXT,
    status TEXT NOT NULL CHECK (status IN ('queued', 'running', 'succeeded', 'failed')),
    payload TEXT NOT NULL,
    result TEXT,
    error TEXT,
    progress TEXT,
    attempts BIGINT NOT NULL,
    max_attempts BIGINT NOT NULL,
    run_after BIGINT NOT NULL,
    lease_owner TEXT,
    lease_until BIGINT,
    created_at BIGINT NOT NULL,
    started_at BIGINT,
    finished_at BIGINT,
    takeovers BIGINT NOT NULL DEFAULT 0,
    max_takeovers BIGINT NOT NULL DEFAULT 10,
    stalled_takeovers BIGINT NOT NULL DEFAULT 0,
    CHECK ((status = 'running') = (lease_owner IS NOT NULL AND lease_until IS NOT NULL))
);
INSERT INTO jobs_new (id, learner_id, kind, subject, status, payload, result, error, progress, attempts,
                      max_attempts, run_after, lease_owner, lease_until, created_at, started_at, finished_at,
                      takeovers, max_takeovers, stalled_takeovers)
SELECT id, learner_id, kind, subject, status, payload, result, error, progress, attempts,
       max_attempts, run_after, lease_owner, lease_until, created_at, started_at, finished_at,
       takeovers, max_takeovers, stalled_takeovers
FROM jobs;
DROP TABLE jobs;
ALTER TABLE jobs_new RENAME TO jobs;
CREATE INDEX jobs_by_status ON jobs (status, run_after);
CREATE INDEX jobs_by_learner ON jobs (learner_id, id);
CREATE INDEX jobs_by_subject ON jobs (learner_id, kind, status, subject);
CREATE INDEX jobs_by_lease_owner ON jobs (lease_owner) WHERE lease_owner IS NOT NULL;
CREATE INDEX tasks_by_catalog_id ON tasks (catalog_id, id);
