-- What requests read, kept up to date as episodes and rewards are written, so that no
-- request scans a learner's history: its episode counts, each task's episode count and
-- latest episode (whose greedy policy gives R̄ₖ), and the best reward posted for each policy.
-- Filled here from the episodes already stored.
ALTER TABLE learners ADD COLUMN episodes_handed_out BIGINT NOT NULL DEFAULT 0;
ALTER TABLE learners ADD COLUMN episodes_rewarded BIGINT NOT NULL DEFAULT 0;
UPDATE learners SET
    episodes_handed_out = (SELECT COUNT(*) FROM episodes e WHERE e.learner_id = learners.id),
    episodes_rewarded = (SELECT COUNT(reward) FROM episodes e WHERE e.learner_id = learners.id);

CREATE TABLE task_episodes (
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    task_id BIGINT NOT NULL REFERENCES tasks (id),
    episodes BIGINT NOT NULL,
    last_episode_id BIGINT NOT NULL,
    PRIMARY KEY (learner_id, task_id)
);
INSERT INTO task_episodes (learner_id, task_id, episodes, last_episode_id)
SELECT learner_id, task_id, COUNT(*), MAX(id) FROM episodes GROUP BY learner_id, task_id;

CREATE TABLE policy_rewards (
    learner_id BIGINT NOT NULL REFERENCES learners (id),
    task_id BIGINT NOT NULL REFERENCES tasks (id),
    actions TEXT NOT NULL,              -- JSON [Action], as in episodes
    reward DOUBLE PRECISION NOT NULL,   -- the best reward posted for it
    PRIMARY KEY (learner_id, task_id, actions)
);
INSERT INTO policy_rewards (learner_id, task_id, actions, reward)
SELECT learner_id, task_id, actions, MAX(reward) FROM episodes WHERE reward IS NOT NULL
GROUP BY learner_id, task_id, actions;
