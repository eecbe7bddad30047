# imitate on PostgreSQL with several processes: two servers (one that only serves requests,
# one that also runs jobs) and a worker that runs jobs without listening, all on one
# database. Build the image from the Dockerfile beside this file:
#
#   printf '%s' "$(openssl rand -hex 32)" > token && chmod 600 token && sudo chown 10001 token
#   docker compose up --build
#
# The servers answer on 127.0.0.1:8080 and 127.0.0.1:8081; both see every learner,
# episode and reward. Scale the workers with `docker compose up --scale worker=3`.
#
# All three run one image, `imitate:local`, built once from the Dockerfile: the services
# share the `x-imitate` block below (the same `build` and `image`), so a rebuild cannot
# leave one of them on an older binary.

x-imitate: &imitate
  image: imitate:local
  build: .

services:
  db:
    image: postgres:15
    environment:
      POSTGRES_USER: imitate
      POSTGRES_PASSWORD: imitate
      POSTGRES_DB: imitate
    volumes:
      - imitate-postgres:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "imitate"]
      interval: 2s
      retries: 30

  web:
    <<: *imitate
    command: ["imitate", "serve", "--bind", "0.0.0.0:8080", "--workers", "0"]
    environment: &imitate-env
      IMITATE_DB: postgres://imitate:imitate@db:5432/imitate
      IMITATE_TOKEN_FILE: /run/secrets/imitate_token
      RUST_LOG: warn,imitate=info
    secrets: [imitate_token]
    ports: ["127.0.0.1:8080:8080"]
    depends_on:
      db: {condition: service_healthy}

  web-and-jobs:
    <<: *imitate
    command: ["imitate", "serve", "--bind", "0.0.0.0:8080"]
    environment: *imitate-env
    secrets: [imitate_token]
    ports: ["127.0.0.1:8081:8080"]
    depends_on:
      db: {condition: service_healthy}

  worker:
    <<: *imitate
    command: ["imitate", "work"]
    environment: *imitate-env
    # The image's HEALTHCHECK asks an HTTP server; a worker does not listen.
    healthcheck:
      disable: true
    depends_on:
      db: {condition: service_healthy}

secrets:
  imitate_token:
    file: ./token

volumes:
  imitate-postgres:
