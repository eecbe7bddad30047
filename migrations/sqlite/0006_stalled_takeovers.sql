-- A job is given up after max_takeovers takeovers *in a row without progress*: a long
-- practice job that moves on between two crashes of its workers is their bystander, not
-- their cause, however often they crash. Each progress write sets the count back to 0;
-- `takeovers` keeps counting them all. Jobs stored before start from what they had.
ALTER TABLE jobs ADD COLUMN stalled_takeovers BIGINT NOT NULL DEFAULT 0;
UPDATE jobs SET stalled_takeovers = takeovers;
