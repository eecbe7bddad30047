-- Learning options added after a learner may have been stored: a stored configuration
-- without one was created by a release that did not have the option, and each missing
-- option is written with the value that release behaved as. Reading it with today's
-- defaults instead would change a running learner's exploration, input or trades under it
-- whenever a default moves. (Development builds between adding `trade` and this migration
-- read a missing `trade` as true; no such database was deployed.) Options already stored
-- win: json_patch applies the stored configuration over these values. SQLite-only, like
-- the strftime of 0001; PostgreSQL would write `'{…}'::jsonb || config::jsonb`.
UPDATE learners
SET config = json_patch(
    '{"summary": false, "per_slot": true, "trade": false, "summary_matched": true,
      "summary_differences": true, "observed_weight_spread": 0.0}',
    config
);
