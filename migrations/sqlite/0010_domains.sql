-- Domains as data (issue 19): a client stores a domain file once and names it by id in the
-- tasks and learners it serves. A stored domain is never changed or deleted: tasks, stored
-- states and actions are written against its grounding. The household is built in and has
-- no row: a task or learner of it keeps domain_id NULL (and the API shows it as domain 0),
-- so every row stored before this migration stays the household's.
CREATE TABLE domains (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL,
    spec TEXT NOT NULL,                 -- JSON DomainFile, as checked and re-written
    created_at BIGINT NOT NULL
);
CREATE INDEX domains_by_name ON domains (name, id);

ALTER TABLE tasks ADD COLUMN domain_id BIGINT REFERENCES domains (id);
ALTER TABLE learners ADD COLUMN domain_id BIGINT REFERENCES domains (id);
