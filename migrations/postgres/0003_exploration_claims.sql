-- Each exploratory episode records which of its learner's explorations it is: the n its
-- search seed was derived from, once per learner. An episode is planned with the count it
-- read and inserted only if no other episode took that n meanwhile (the unique index; on a
-- conflict the service plans again with a later n), so planning an exploratory episode
-- commits once, its count with its episode, instead of committing the count first.
-- Episodes stored before have none (NULL, which the index does not compare): their n are
-- all below the learner's count, where every later one starts. As SQLite 0009.
ALTER TABLE episodes ADD COLUMN exploration BIGINT;
CREATE UNIQUE INDEX episodes_by_exploration ON episodes (learner_id, exploration);
