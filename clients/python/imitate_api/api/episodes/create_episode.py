from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.create_episode import CreateEpisode
from ...models.episode import Episode
from ...models.error import Error
from ...types import Response


def _get_kwargs(
    id: int,
    *,
    body: CreateEpisode,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/learners/{id}/episodes".format(
            id=quote(str(id), safe=""),
        ),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Episode | Error | None:
    if response.status_code == 201:
        response_201 = Episode.from_dict(response.json())

        return response_201

    if response.status_code == 400:
        response_400 = Error.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Error.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = Error.from_dict(response.json())

        return response_404

    if response.status_code == 409:
        response_409 = Error.from_dict(response.json())

        return response_409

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Episode | Error]:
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
    body: CreateEpisode,
) -> Response[Episode | Error]:
    """Plan an episode

     404 when the learner does not exist; 422 `invalid` when the task does not exist, has more objects
    than the learner distinguishes, or the learner cannot finish it; 422 `search_gave_up` when the
    search for the policy gave up: it expanded the learner's `node_budget`, or the server's planning
    time limit passed (30 s by default, `serve --planning-secs`). Nothing is stored then; the same
    request may succeed with a larger budget, a better-trained network or, for a time limit, on a less
    busy server. A client that disconnects while its episode is planned stops the search.

    Args:
        id (int):
        body (CreateEpisode): A request to plan an episode.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Episode | Error]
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
    body: CreateEpisode,
) -> Episode | Error | None:
    """Plan an episode

     404 when the learner does not exist; 422 `invalid` when the task does not exist, has more objects
    than the learner distinguishes, or the learner cannot finish it; 422 `search_gave_up` when the
    search for the policy gave up: it expanded the learner's `node_budget`, or the server's planning
    time limit passed (30 s by default, `serve --planning-secs`). Nothing is stored then; the same
    request may succeed with a larger budget, a better-trained network or, for a time limit, on a less
    busy server. A client that disconnects while its episode is planned stops the search.

    Args:
        id (int):
        body (CreateEpisode): A request to plan an episode.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Episode | Error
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
    body: CreateEpisode,
) -> Response[Episode | Error]:
    """Plan an episode

     404 when the learner does not exist; 422 `invalid` when the task does not exist, has more objects
    than the learner distinguishes, or the learner cannot finish it; 422 `search_gave_up` when the
    search for the policy gave up: it expanded the learner's `node_budget`, or the server's planning
    time limit passed (30 s by default, `serve --planning-secs`). Nothing is stored then; the same
    request may succeed with a larger budget, a better-trained network or, for a time limit, on a less
    busy server. A client that disconnects while its episode is planned stops the search.

    Args:
        id (int):
        body (CreateEpisode): A request to plan an episode.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Episode | Error]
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
    body: CreateEpisode,
) -> Episode | Error | None:
    """Plan an episode

     404 when the learner does not exist; 422 `invalid` when the task does not exist, has more objects
    than the learner distinguishes, or the learner cannot finish it; 422 `search_gave_up` when the
    search for the policy gave up: it expanded the learner's `node_budget`, or the server's planning
    time limit passed (30 s by default, `serve --planning-secs`). Nothing is stored then; the same
    request may succeed with a larger budget, a better-trained network or, for a time limit, on a less
    busy server. A client that disconnects while its episode is planned stops the search.

    Args:
        id (int):
        body (CreateEpisode): A request to plan an episode.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Episode | Error
    """

    return (
        await asyncio_detailed(
            id=id,
            client=client,
            body=body,
        )
    ).parsed
