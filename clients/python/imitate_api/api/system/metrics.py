from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.error import Error
from ...types import Response


def _get_kwargs() -> dict[str, Any]:

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/metrics",
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Error | str | None:
    if response.status_code == 200:
        response_200 = response.text
        return response_200

    if response.status_code == 421:
        response_421 = Error.from_dict(response.json())

        return response_421

    if response.status_code == 500:
        response_500 = Error.from_dict(response.json())

        return response_500

    if 400 <= response.status_code <= 499:
        response_4xx = Error.from_dict(response.json())

        return response_4xx

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Error | str]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
) -> Response[Error | str]:
    """Prometheus metrics

     Prometheus text. This process's own series carry a `process` label (its host and pid) and are summed
    over processes: `imitate_http_requests_total{status}` (by status class), the histogram
    `imitate_http_request_duration_seconds{method, route, status}` (route is the matched template, e.g.
    `/v1/learners/{id}`, or `unmatched`), the histogram `imitate_job_duration_seconds{kind, outcome}`
    (outcome `succeeded`, `failed`, `handed_back` or `lost_lease`; a practice job's time includes the
    chain jobs it runs), `imitate_workers_busy` and `imitate_metrics_scrape_seconds`. The database-wide
    gauges `imitate_learners`, `imitate_episodes`, `imitate_rewards` and `imitate_jobs{status}` carry no
    `process` label: every process reports the same values, so aggregate them with `max`, not `sum`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Error | str]
    """

    kwargs = _get_kwargs()

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
) -> Error | str | None:
    """Prometheus metrics

     Prometheus text. This process's own series carry a `process` label (its host and pid) and are summed
    over processes: `imitate_http_requests_total{status}` (by status class), the histogram
    `imitate_http_request_duration_seconds{method, route, status}` (route is the matched template, e.g.
    `/v1/learners/{id}`, or `unmatched`), the histogram `imitate_job_duration_seconds{kind, outcome}`
    (outcome `succeeded`, `failed`, `handed_back` or `lost_lease`; a practice job's time includes the
    chain jobs it runs), `imitate_workers_busy` and `imitate_metrics_scrape_seconds`. The database-wide
    gauges `imitate_learners`, `imitate_episodes`, `imitate_rewards` and `imitate_jobs{status}` carry no
    `process` label: every process reports the same values, so aggregate them with `max`, not `sum`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Error | str
    """

    return sync_detailed(
        client=client,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
) -> Response[Error | str]:
    """Prometheus metrics

     Prometheus text. This process's own series carry a `process` label (its host and pid) and are summed
    over processes: `imitate_http_requests_total{status}` (by status class), the histogram
    `imitate_http_request_duration_seconds{method, route, status}` (route is the matched template, e.g.
    `/v1/learners/{id}`, or `unmatched`), the histogram `imitate_job_duration_seconds{kind, outcome}`
    (outcome `succeeded`, `failed`, `handed_back` or `lost_lease`; a practice job's time includes the
    chain jobs it runs), `imitate_workers_busy` and `imitate_metrics_scrape_seconds`. The database-wide
    gauges `imitate_learners`, `imitate_episodes`, `imitate_rewards` and `imitate_jobs{status}` carry no
    `process` label: every process reports the same values, so aggregate them with `max`, not `sum`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Error | str]
    """

    kwargs = _get_kwargs()

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
) -> Error | str | None:
    """Prometheus metrics

     Prometheus text. This process's own series carry a `process` label (its host and pid) and are summed
    over processes: `imitate_http_requests_total{status}` (by status class), the histogram
    `imitate_http_request_duration_seconds{method, route, status}` (route is the matched template, e.g.
    `/v1/learners/{id}`, or `unmatched`), the histogram `imitate_job_duration_seconds{kind, outcome}`
    (outcome `succeeded`, `failed`, `handed_back` or `lost_lease`; a practice job's time includes the
    chain jobs it runs), `imitate_workers_busy` and `imitate_metrics_scrape_seconds`. The database-wide
    gauges `imitate_learners`, `imitate_episodes`, `imitate_rewards` and `imitate_jobs{status}` carry no
    `process` label: every process reports the same values, so aggregate them with `max`, not `sum`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Error | str
    """

    return (
        await asyncio_detailed(
            client=client,
        )
    ).parsed
