from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.domain import Domain
from ...models.domain_file import DomainFile
from ...models.error import Error
from ...types import Response


def _get_kwargs(
    *,
    body: DomainFile,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/domains",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Domain | Error | None:
    if response.status_code == 200:
        response_200 = Domain.from_dict(response.json())

        return response_200

    if response.status_code == 201:
        response_201 = Domain.from_dict(response.json())

        return response_201

    if response.status_code == 400:
        response_400 = Error.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Error.from_dict(response.json())

        return response_401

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Domain | Error]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: DomainFile,
) -> Response[Domain | Error]:
    """Store a domain file

     The file is checked as `imitate domain check` checks it, and against the work it could cause with
    this server's most objects (at most 100,000 variable bindings to list one state's imitator actions
    and relations, 10,000,000 to apply a demonstrator action, 65,536 facts a state); 422 names the
    fault, and nothing is stored. A domain is never changed once stored. 201 for a new domain, 200 when
    the same file (as checked) was stored before, or is the household's own (domain 0); a file named
    `household` that is not the household's is refused.

    Args:
        body (DomainFile): A domain of imitate: object kinds, constants, predicates, the agent
            relation and the actions of the imitator and the demonstrator (docs/domains.md). The
            schema checks the shape; `imitate domain check FILE` also checks names, arities, variables
            and costs.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Domain | Error]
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
    body: DomainFile,
) -> Domain | Error | None:
    """Store a domain file

     The file is checked as `imitate domain check` checks it, and against the work it could cause with
    this server's most objects (at most 100,000 variable bindings to list one state's imitator actions
    and relations, 10,000,000 to apply a demonstrator action, 65,536 facts a state); 422 names the
    fault, and nothing is stored. A domain is never changed once stored. 201 for a new domain, 200 when
    the same file (as checked) was stored before, or is the household's own (domain 0); a file named
    `household` that is not the household's is refused.

    Args:
        body (DomainFile): A domain of imitate: object kinds, constants, predicates, the agent
            relation and the actions of the imitator and the demonstrator (docs/domains.md). The
            schema checks the shape; `imitate domain check FILE` also checks names, arities, variables
            and costs.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Domain | Error
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: DomainFile,
) -> Response[Domain | Error]:
    """Store a domain file

     The file is checked as `imitate domain check` checks it, and against the work it could cause with
    this server's most objects (at most 100,000 variable bindings to list one state's imitator actions
    and relations, 10,000,000 to apply a demonstrator action, 65,536 facts a state); 422 names the
    fault, and nothing is stored. A domain is never changed once stored. 201 for a new domain, 200 when
    the same file (as checked) was stored before, or is the household's own (domain 0); a file named
    `household` that is not the household's is refused.

    Args:
        body (DomainFile): A domain of imitate: object kinds, constants, predicates, the agent
            relation and the actions of the imitator and the demonstrator (docs/domains.md). The
            schema checks the shape; `imitate domain check FILE` also checks names, arities, variables
            and costs.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Domain | Error]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: DomainFile,
) -> Domain | Error | None:
    """Store a domain file

     The file is checked as `imitate domain check` checks it, and against the work it could cause with
    this server's most objects (at most 100,000 variable bindings to list one state's imitator actions
    and relations, 10,000,000 to apply a demonstrator action, 65,536 facts a state); 422 names the
    fault, and nothing is stored. A domain is never changed once stored. 201 for a new domain, 200 when
    the same file (as checked) was stored before, or is the household's own (domain 0); a file named
    `household` that is not the household's is refused.

    Args:
        body (DomainFile): A domain of imitate: object kinds, constants, predicates, the agent
            relation and the actions of the imitator and the demonstrator (docs/domains.md). The
            schema checks the shape; `imitate domain check FILE` also checks names, arities, variables
            and costs.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Domain | Error
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
