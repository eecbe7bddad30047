from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.create_task_from_catalog import CreateTaskFromCatalog
from ...models.create_task_from_spec import CreateTaskFromSpec
from ...models.error import Error
from ...models.task_view import TaskView
from ...types import Response


def _get_kwargs(
    *,
    body: CreateTaskFromCatalog | CreateTaskFromSpec,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/tasks",
    }

    if isinstance(body, CreateTaskFromCatalog):
        _kwargs["json"] = body.to_dict()
    else:
        _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Error | TaskView | None:
    if response.status_code == 201:
        response_201 = TaskView.from_dict(response.json())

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Error | TaskView]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: CreateTaskFromCatalog | CreateTaskFromSpec,
) -> Response[Error | TaskView]:
    """Store a task

     404 when `catalog_id` names no catalog instance; 422 when the body gives both or neither of
    `catalog_id` and `task`, or the task is not valid (`invalid`; also when the domain's imitator, with
    every action it has, cannot do it), or when that capability check passed the server's planning time
    limit (`search_gave_up`).

    Args:
        body (CreateTaskFromCatalog | CreateTaskFromSpec): A request to store a task: exactly one
            of `catalog_id` and `task`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Error | TaskView]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: CreateTaskFromCatalog | CreateTaskFromSpec,
) -> Error | TaskView | None:
    """Store a task

     404 when `catalog_id` names no catalog instance; 422 when the body gives both or neither of
    `catalog_id` and `task`, or the task is not valid (`invalid`; also when the domain's imitator, with
    every action it has, cannot do it), or when that capability check passed the server's planning time
    limit (`search_gave_up`).

    Args:
        body (CreateTaskFromCatalog | CreateTaskFromSpec): A request to store a task: exactly one
            of `catalog_id` and `task`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Error | TaskView
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: CreateTaskFromCatalog | CreateTaskFromSpec,
) -> Response[Error | TaskView]:
    """Store a task

     404 when `catalog_id` names no catalog instance; 422 when the body gives both or neither of
    `catalog_id` and `task`, or the task is not valid (`invalid`; also when the domain's imitator, with
    every action it has, cannot do it), or when that capability check passed the server's planning time
    limit (`search_gave_up`).

    Args:
        body (CreateTaskFromCatalog | CreateTaskFromSpec): A request to store a task: exactly one
            of `catalog_id` and `task`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Error | TaskView]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: CreateTaskFromCatalog | CreateTaskFromSpec,
) -> Error | TaskView | None:
    """Store a task

     404 when `catalog_id` names no catalog instance; 422 when the body gives both or neither of
    `catalog_id` and `task`, or the task is not valid (`invalid`; also when the domain's imitator, with
    every action it has, cannot do it), or when that capability check passed the server's planning time
    limit (`search_gave_up`).

    Args:
        body (CreateTaskFromCatalog | CreateTaskFromSpec): A request to store a task: exactly one
            of `catalog_id` and `task`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Error | TaskView
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
