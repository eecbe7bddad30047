# syntax=docker/dockerfile:1
# imitate serve in a container: a multi-stage build, run as a non-root user, with the
# database on a volume and the write token from a file (a Docker or Kubernetes secret).
#
#   docker build -t imitate .
#   printf '%s' "$(openssl rand -hex 32)" > token
#   chmod 600 token && sudo chown 10001 token    # the image's user, and nobody else
#   docker run -p 8080:8080 -v imitate-data:/data \
#       -v "$PWD/token:/run/secrets/imitate_token:ro" imitate
#
# The server refuses to listen on 0.0.0.0 without a token, so the token file is required.
# The build needs BuildKit (the default builder since Docker 23) for its cache mounts.

FROM rust:1.95-bookworm AS build
WORKDIR /src
# Everything cargo reads, copied as it is: no placeholder sources to keep in step with
# Cargo.toml (every [[bench]] must exist for cargo to read the manifest at all). What keeps
# a rebuild fast is the cache mounts (BuildKit): the registry and target/ survive between
# builds, so a source change recompiles this crate only. target/ is a cache, not a layer,
# so the binary is copied out of it in the same step. scripts/check-dockerfile (run by
# scripts/test) replays these steps against the manifest.
COPY Cargo.toml Cargo.lock ./
COPY src src
COPY migrations migrations
COPY benches benches
COPY openapi openapi
COPY domains domains
RUN --mount=type=cache,target=/usr/local/cargo/registry \
    --mount=type=cache,target=/src/target \
    cargo build --release --locked --bin imitate \
    && cp target/release/imitate /usr/local/bin/imitate

FROM debian:bookworm-slim
RUN useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin imitate \
    && mkdir -p /data && chown imitate /data
COPY --from=build /usr/local/bin/imitate /usr/local/bin/imitate
USER imitate
WORKDIR /data
VOLUME /data
# IMITATE_BIND is read by `serve` and by `healthcheck` alike, so the check asks the port the
# server listens on (on loopback: 0.0.0.0 is asked as 127.0.0.1).
ENV IMITATE_DB=/data/imitate.db \
    IMITATE_BIND=0.0.0.0:8080 \
    IMITATE_TOKEN_FILE=/run/secrets/imitate_token \
    RUST_LOG=warn,imitate=info
EXPOSE 8080
STOPSIGNAL SIGTERM
# `imitate healthcheck`: GET /healthz on loopback, exit 0 if it answers 200 "ok" (no curl in
# the image). The start period covers the migrations of a first start.
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["imitate", "healthcheck", "--timeout", "4"]
CMD ["imitate", "serve"]
