from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.domain_file_actions_item_parameters_item import DomainFileActionsItemParametersItem
    from ..models.domain_file_condition import DomainFileCondition
    from ..models.domain_file_effect import DomainFileEffect


T = TypeVar("T", bound="DomainFileActionsItem")


@_attrs_define
class DomainFileActionsItem:
    """
    Attributes:
        name (str):
        cost (float):
        effects (list[DomainFileEffect]):
        parameters (list[DomainFileActionsItemParametersItem] | Unset):
        require (list[DomainFileCondition] | Unset):
    """

    name: str
    cost: float
    effects: list[DomainFileEffect]
    parameters: list[DomainFileActionsItemParametersItem] | Unset = UNSET
    require: list[DomainFileCondition] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        cost = self.cost

        effects = []
        for effects_item_data in self.effects:
            effects_item = effects_item_data.to_dict()
            effects.append(effects_item)

        parameters: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.parameters, Unset):
            parameters = []
            for parameters_item_data in self.parameters:
                parameters_item = parameters_item_data.to_dict()
                parameters.append(parameters_item)

        require: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.require, Unset):
            require = []
            for require_item_data in self.require:
                require_item = require_item_data.to_dict()
                require.append(require_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
                "cost": cost,
                "effects": effects,
            }
        )
        if parameters is not UNSET:
            field_dict["parameters"] = parameters
        if require is not UNSET:
            field_dict["require"] = require

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.domain_file_actions_item_parameters_item import DomainFileActionsItemParametersItem  # noqa: PLC0415
        from ..models.domain_file_condition import DomainFileCondition  # noqa: PLC0415
        from ..models.domain_file_effect import DomainFileEffect  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name")

        cost = d.pop("cost")

        effects = []
        _effects = d.pop("effects")
        for effects_item_data in _effects:
            effects_item = DomainFileEffect.from_dict(effects_item_data)

            effects.append(effects_item)

        _parameters = d.pop("parameters", UNSET)
        parameters: list[DomainFileActionsItemParametersItem] | Unset = UNSET
        if _parameters is not UNSET:
            parameters = []
            for parameters_item_data in _parameters:
                parameters_item = DomainFileActionsItemParametersItem.from_dict(parameters_item_data)

                parameters.append(parameters_item)

        _require = d.pop("require", UNSET)
        require: list[DomainFileCondition] | Unset = UNSET
        if _require is not UNSET:
            require = []
            for require_item_data in _require:
                require_item = DomainFileCondition.from_dict(require_item_data)

                require.append(require_item)

        domain_file_actions_item = cls(
            name=name,
            cost=cost,
            effects=effects,
            parameters=parameters,
            require=require,
        )

        return domain_file_actions_item
