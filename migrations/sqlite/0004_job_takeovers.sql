-- A job whose worker died (crashed, or was killed with SIGKILL) is taken over once its lease
-- runs out. That is no failure of the job's: takeovers are counted apart from attempts, with
-- their own, higher limit, so that a job is given up after `max_attempts` failures of its
-- own, or after `max_takeovers` workers in a row died running it (a job that takes its
-- worker down every time, say by running out of memory, must not do so for ever). Jobs
-- stored before this migration counted their takeovers as attempts; they keep them.
ALTER TABLE jobs ADD COLUMN takeovers BIGINT NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN max_takeovers BIGINT NOT NULL DEFAULT 10;

-- The episodes a practice job planned: a takeover looks for the one its dead worker left
-- without a reward.
CREATE INDEX episodes_by_job ON episodes (job_id, id);
