from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.error import Error
from ...models.job import Job
from ...models.start_practice import StartPractice
from ...types import Response


def _get_kwargs(
    id: int,
    *,
    body: StartPractice,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/learners/{id}/practice".format(
            id=quote(str(id), safe=""),
        ),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Error | Job | None:
    if response.status_code == 202:
        response_202 = Job.from_dict(response.json())

        return response_202

    if response.status_code == 400:
        response_400 = Error.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Error.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = Error.from_dict(response.json())

        return response_404

    if response.status_code == 413:
        response_413 = Error.from_dict(response.json())

        return response_413

    if response.status_code == 415:
        response_415 = Error.from_dict(response.json())

        return response_415

    if response.status_code == 421:
        response_421 = Error.from_dict(response.json())

        return response_421

    if response.status_code == 422:
        response_422 = Error.from_dict(response.json())

        return response_422

    if response.status_code == 500:
        response_500 = Error.from_dict(response.json())

        return response_500

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Error | Job]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: int,
    *,
    client: AuthenticatedClient,
    body: StartPractice,
) -> Response[Error | Job]:
    """Start a practice job

     A worker runs the episodes against the built-in simulator; the derivation and retraining a reward
    sets off run, in order, before the next episode is planned, so the same learner, tasks and seed give
    the same episodes, counters and network versions. 404 when the learner does not exist; 422 when a
    task or catalog id is unknown or the counts are out of range.

    Args:
        id (int):
        body (StartPractice): A request to start a practice job against the built-in simulator.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Error | Job]
    """

    kwargs = _get_kwargs(
        id=id,
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    id: int,
    *,
    client: AuthenticatedClient,
    body: StartPractice,
) -> Error | Job | None:
    """Start a practice job

     A worker runs the episodes against the built-in simulator; the derivation and retraining a reward
    sets off run, in order, before the next episode is planned, so the same learner, tasks and seed give
    the same episodes, counters and network versions. 404 when the learner does not exist; 422 when a
    task or catalog id is unknown or the counts are out of range.

    Args:
        id (int):
        body (StartPractice): A request to start a practice job against the built-in simulator.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Error | Job
    """

    return sync_detailed(
        id=id,
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    id: int,
    *,
    client: AuthenticatedClient,
    body: StartPractice,
) -> Response[Error | Job]:
    """Start a practice job

     A worker runs the episodes against the built-in simulator; the derivation and retraining a reward
    sets off run, in order, before the next episode is planned, so the same learner, tasks and seed give
    the same episodes, counters and network versions. 404 when the learner does not exist; 422 when a
    task or catalog id is unknown or the counts are out of range.

    Args:
        id (int):
        body (StartPractice): A request to start a practice job against the built-in simulator.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Error | Job]
    """

    kwargs = _get_kwargs(
        id=id,
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    id: int,
    *,
    client: AuthenticatedClient,
    body: StartPractice,
) -> Error | Job | None:
    """Start a practice job

     A worker runs the episodes against the built-in simulator; the derivation and retraining a reward
    sets off run, in order, before the next episode is planned, so the same learner, tasks and seed give
    the same episodes, counters and network versions. 404 when the learner does not exist; 422 when a
    task or catalog id is unknown or the counts are out of range.

    Args:
        id (int):
        body (StartPractice): A request to start a practice job against the built-in simulator.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Error | Job
    """

    return (
        await asyncio_detailed(
            id=id,
            client=client,
            body=body,
        )
    ).parsed
