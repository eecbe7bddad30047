from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="ErrorDetail")


@_attrs_define
class ErrorDetail:
    """
    Attributes:
        code (str): A stable, machine-readable code: `bad_request` (also a request that cannot be parsed at all),
            `bad_host` (more than one `Host`), `uri_too_long`, `headers_too_large`, `bad_json` (JSON syntax),
            `duplicate_key` (an object names a key twice), `invalid_json` (JSON of the wrong shape: a missing, unknown or
            mistyped field), `bad_path`, `bad_query`, `unsupported_media_type`, `unsupported_encoding` (a `Content-Encoding`
            other than `identity`), `too_large`, `unauthorized`, `not_found`, `no_route`, `method_not_allowed`,
            `misdirected_request` (a server without a token asked under a non-loopback `Host`), `conflict`, `invalid` (well-
            formed but refused content), `search_gave_up` (planning an episode, the search ran out of node budget or time:
            nothing in the request is wrong), `internal`.
        message (str): What went wrong, for people.
    """

    code: str
    message: str

    def to_dict(self) -> dict[str, Any]:
        code = self.code

        message = self.message

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "code": code,
                "message": message,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        code = d.pop("code")

        message = d.pop("message")

        error_detail = cls(
            code=code,
            message=message,
        )

        return error_detail
