-- The service's schema. Portable SQL where SQLite and PostgreSQL agree: BIGINT ids and
-- millisecond timestamps, TEXT JSON documents, DOUBLE PRECISION, ON CONFLICT upserts and
-- RETURNING. The one SQLite-only spelling is `INTEGER PRIMARY KEY` (a PostgreSQL migration
-- would say `BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY`).

-- One imitator: its body (actions and costs), its hyper-parameters and where it stands.
CREATE TABLE learners (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL,
    agent TEXT NOT NULL,                -- JSON AgentSpec
    config TEXT NOT NULL,               -- JSON LearningConfig
    seed BIGINT NOT NULL,
    network_version BIGINT NOT NULL,    -- the current version, in network_versions
    counters TEXT NOT NULL,             -- JSON Counters (Table 4.1)
    explorations BIGINT NOT NULL,       -- exploratory episodes handed out: σ decays with it
    created_at BIGINT NOT NULL
);

-- A demonstration and the imitator's environment (and the simulator's reward rule).
CREATE TABLE tasks (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL,
    catalog_id TEXT,                    -- set when the task came from the built-in catalog
    spec TEXT NOT NULL,                 -- JSON Task
    created_at BIGINT NOT NULL
);

-- The line of network versions of each learner: version 0 is the untrained network.
CREATE TABLE network_versions (
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    version BIGINT NOT NULL,
    parent_version BIGINT,
    job_id BIGINT,                      -- the retraining job that wrote it
    weights TEXT NOT NULL,              -- JSON DistanceNetwork
    stats TEXT NOT NULL,                -- JSON training statistics
    created_at BIGINT NOT NULL,
    PRIMARY KEY (learner_id, version)
);

-- One practical experience: the policy handed out, how it was planned, and its reward.
CREATE TABLE episodes (
    id INTEGER PRIMARY KEY,
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    task_id BIGINT NOT NULL REFERENCES tasks (id),
    mode TEXT NOT NULL,                 -- exploit | explore
    network_version BIGINT NOT NULL,
    sigma DOUBLE PRECISION NOT NULL,    -- 0 for exploit
    search_seed BIGINT NOT NULL,        -- with the version and σ, this reproduces the search tree
    actions TEXT NOT NULL,              -- JSON [Action]
    path TEXT NOT NULL,                 -- JSON [PathPair]: the state pairs of the policy
    greedy_actions TEXT NOT NULL,       -- JSON [Action]: the current policy when it was planned
    total_cost DOUBLE PRECISION NOT NULL,
    nodes_expanded BIGINT NOT NULL,
    reward DOUBLE PRECISION,
    rewarded_at BIGINT,
    job_id BIGINT,                      -- the practice job that ran it, if any
    created_at BIGINT NOT NULL
);
CREATE INDEX episodes_by_learner ON episodes (learner_id, id);
CREATE INDEX episodes_by_task ON episodes (learner_id, task_id);

-- Accepted distance targets: what every retraining fits, so earlier tasks are not forgotten.
CREATE TABLE training_targets (
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    input_key TEXT NOT NULL,            -- the active indices of the one-hot input, e.g. "3,17,40"
    target DOUBLE PRECISION NOT NULL,
    network_version BIGINT NOT NULL,    -- the version whose retraining accepted it
    PRIMARY KEY (learner_id, input_key)
);

-- The best policy of each learned task: verification insists the network still yields it.
CREATE TABLE learned_policies (
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    task_id BIGINT NOT NULL REFERENCES tasks (id),
    reward DOUBLE PRECISION NOT NULL,
    actions TEXT NOT NULL,
    path TEXT NOT NULL,
    network_version BIGINT NOT NULL,
    PRIMARY KEY (learner_id, task_id)
);

-- Improvements that failed verification at a network version: not retried there.
CREATE TABLE failed_attempts (
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    task_id BIGINT NOT NULL REFERENCES tasks (id),
    actions TEXT NOT NULL,
    network_version BIGINT NOT NULL,
    PRIMARY KEY (learner_id, task_id, actions, network_version)
);

-- Off-line work. A running job belongs to the worker named in lease_owner until lease_until;
-- after that any worker may take it over.
CREATE TABLE jobs (
    id INTEGER PRIMARY KEY,
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    kind TEXT NOT NULL,                 -- derivation | retraining | practice
    subject TEXT,                       -- what it is about, e.g. "task:12": queued derivations coalesce by it
    status TEXT NOT NULL,               -- queued | running | succeeded | failed
    payload TEXT NOT NULL,
    result TEXT,
    error TEXT,
    progress TEXT,                      -- JSON, updated while running
    attempts BIGINT NOT NULL,
    max_attempts BIGINT NOT NULL,
    run_after BIGINT NOT NULL,
    lease_owner TEXT,
    lease_until BIGINT,
    created_at BIGINT NOT NULL,
    started_at BIGINT,
    finished_at BIGINT
);
CREATE INDEX jobs_by_status ON jobs (status, run_after);
CREATE INDEX jobs_by_learner ON jobs (learner_id, id);
CREATE INDEX jobs_by_subject ON jobs (learner_id, kind, status, subject);

-- Learning events over time, for dashboards: versions, derivations and their outcomes.
CREATE TABLE progress_events (
    id INTEGER PRIMARY KEY,
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    at BIGINT NOT NULL,
    kind TEXT NOT NULL,
    data TEXT NOT NULL
);
CREATE INDEX progress_by_learner ON progress_events (learner_id, id);
