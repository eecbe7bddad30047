-- The network input of encoding version 2 compares objects by their features instead of
-- tying them across the two sides by name, and the options that chose among the version-1
-- layouts are retired: a stored configuration drops them, so that it still reads. Such a
-- learner's network (encoding version 1) is refused with its version named when it is
-- next used: it was trained on an input this release no longer builds, and it cannot be
-- converted. SQLite's json_remove; PostgreSQL would write `config::jsonb - '{…}'::text[]`.
UPDATE learners
SET config = json_remove(
    config,
    '$.summary', '$.per_slot', '$.comparisons', '$.summary_matched', '$.summary_differences', '$.max_objects'
);
