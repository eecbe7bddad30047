-- Learning options added after a learner may have been stored: a stored configuration
-- without one was created, and has run, with the behaviour from before the option existed.
-- Reading it with today's defaults would change a running learner's exploration or trades
-- under it, so each missing option is written with that earlier value. Options already
-- stored win (json_patch applies the stored configuration over these values).
UPDATE learners
SET config = json_patch(
    '{"summary": false, "per_slot": true, "trade": false, "summary_matched": true,
      "summary_differences": true, "observed_weight_spread": 0.0}',
    config
);
