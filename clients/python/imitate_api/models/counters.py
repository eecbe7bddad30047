from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Counters")


@_attrs_define
class Counters:
    """Table 4.1's counters.

    Attributes:
        practical_experiences (int): p: practical experiences (policies executed).
        steps (int): Training steps taken.
        improvements (int): Better policies found.
        verified (int): Improvements whose verification succeeded.
        failed (int): Improvements given up.
        known_failures (int): Better policies found again under a version at which learning them had failed.
        trades (int): Improvements accepted by a trade: tasks that had earned nothing lose less than the improvement
            gains.
        restarts (int): Retrainings that found the network saturated (no gradient, error above the goal) and started
            again from fresh weights.
        max_derivations (int): The most derivation rounds one improvement needed.
        max_updates (int): The most SCG epochs one improvement needed.
        total_updates (int): All SCG epochs.
    """

    practical_experiences: int
    steps: int
    improvements: int
    verified: int
    failed: int
    known_failures: int
    trades: int
    restarts: int
    max_derivations: int
    max_updates: int
    total_updates: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        practical_experiences = self.practical_experiences

        steps = self.steps

        improvements = self.improvements

        verified = self.verified

        failed = self.failed

        known_failures = self.known_failures

        trades = self.trades

        restarts = self.restarts

        max_derivations = self.max_derivations

        max_updates = self.max_updates

        total_updates = self.total_updates

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "practical_experiences": practical_experiences,
                "steps": steps,
                "improvements": improvements,
                "verified": verified,
                "failed": failed,
                "known_failures": known_failures,
                "trades": trades,
                "restarts": restarts,
                "max_derivations": max_derivations,
                "max_updates": max_updates,
                "total_updates": total_updates,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        practical_experiences = d.pop("practical_experiences")

        steps = d.pop("steps")

        improvements = d.pop("improvements")

        verified = d.pop("verified")

        failed = d.pop("failed")

        known_failures = d.pop("known_failures")

        trades = d.pop("trades")

        restarts = d.pop("restarts")

        max_derivations = d.pop("max_derivations")

        max_updates = d.pop("max_updates")

        total_updates = d.pop("total_updates")

        counters = cls(
            practical_experiences=practical_experiences,
            steps=steps,
            improvements=improvements,
            verified=verified,
            failed=failed,
            known_failures=known_failures,
            trades=trades,
            restarts=restarts,
            max_derivations=max_derivations,
            max_updates=max_updates,
            total_updates=total_updates,
        )

        counters.additional_properties = d
        return counters

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
