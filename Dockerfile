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

FROM rust:1.95-bookworm AS build
WORKDIR /src
# Dependencies first, so that a source change does not rebuild them.
COPY Cargo.toml Cargo.lock ./
RUN mkdir -p src benches && echo 'fn main() {}' > src/main.rs && touch src/lib.rs \
    && for b in planner network service_load; do echo 'fn main() {}' > benches/$b.rs; done \
    && cargo build --release --locked --bin imitate
COPY src src
COPY migrations migrations
COPY benches benches
# The real sources are older than the placeholder build: touch them so cargo rebuilds.
RUN touch src/main.rs src/lib.rs && cargo build --release --locked --bin imitate

FROM debian:bookworm-slim
RUN useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin imitate \
    && mkdir -p /data && chown imitate /data
COPY --from=build /src/target/release/imitate /usr/local/bin/imitate
USER imitate
WORKDIR /data
VOLUME /data
ENV IMITATE_DB=/data/imitate.db \
    IMITATE_TOKEN_FILE=/run/secrets/imitate_token \
    RUST_LOG=warn,imitate=info
EXPOSE 8080
STOPSIGNAL SIGTERM
CMD ["imitate", "serve", "--bind", "0.0.0.0:8080"]
