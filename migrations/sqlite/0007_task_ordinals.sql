-- The order in which a learner first practised its tasks: 0 for its first task, 1 for the
-- next, and so on. Learning keys a learner's tasks by it rather than by their row ids, so
-- that the same practice learns the same on any database: a task's row id depends on what
-- else the database holds (with ids 6 to 11, "10" sorts before "6" as text, and the
-- learner's verification and derivation visit its tasks in key order). Filled here from
-- the episodes already stored: a task's first episode gives its place. Every later
-- task_episodes row is inserted with the next ordinal (storage::episodes::insert).
ALTER TABLE task_episodes ADD COLUMN ordinal BIGINT NOT NULL DEFAULT 0;
UPDATE task_episodes SET ordinal = ranked.ordinal
FROM (
    SELECT learner_id, task_id, ROW_NUMBER() OVER (PARTITION BY learner_id ORDER BY MIN(id)) - 1 AS ordinal
    FROM episodes GROUP BY learner_id, task_id
) AS ranked
WHERE ranked.learner_id = task_episodes.learner_id AND ranked.task_id = task_episodes.task_id;
CREATE UNIQUE INDEX task_episodes_by_ordinal ON task_episodes (learner_id, ordinal);
