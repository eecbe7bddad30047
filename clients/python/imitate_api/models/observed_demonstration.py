from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.demonstrated_object import DemonstratedObject
    from ..models.observed_state import ObservedState
    from ..models.observed_state_with_links import ObservedStateWithLinks


T = TypeVar("T", bound="ObservedDemonstration")


@_attrs_define
class ObservedDemonstration:
    """
    Attributes:
        objects (list[DemonstratedObject]):
        states (list[ObservedState | ObservedStateWithLinks]): Each observed state: present object → relation; in a
            domain that shows relations between objects (the kitchen's IN and ON), `{"relations": {…}, "links": [["in",
            "Mug", "Cupboard"], …]}`.
    """

    objects: list[DemonstratedObject]
    states: list[ObservedState | ObservedStateWithLinks]

    def to_dict(self) -> dict[str, Any]:
        from ..models.observed_state_with_links import ObservedStateWithLinks  # noqa: PLC0415

        objects = []
        for objects_item_data in self.objects:
            objects_item = objects_item_data.to_dict()
            objects.append(objects_item)

        states = []
        for states_item_data in self.states:
            states_item: dict[str, Any]
            if isinstance(states_item_data, ObservedStateWithLinks):
                states_item = states_item_data.to_dict()
            else:
                states_item = states_item_data.to_dict()

            states.append(states_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "objects": objects,
                "states": states,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.demonstrated_object import DemonstratedObject  # noqa: PLC0415
        from ..models.observed_state import ObservedState  # noqa: PLC0415
        from ..models.observed_state_with_links import ObservedStateWithLinks  # noqa: PLC0415

        d = dict(src_dict)
        objects = []
        _objects = d.pop("objects")
        for objects_item_data in _objects:
            objects_item = DemonstratedObject.from_dict(objects_item_data)

            objects.append(objects_item)

        states = []
        _states = d.pop("states")
        for states_item_data in _states:

            def _parse_states_item(data: object) -> ObservedState | ObservedStateWithLinks:
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    states_item_type_0 = ObservedStateWithLinks.from_dict(data)

                    return states_item_type_0
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                if not isinstance(data, dict):
                    raise TypeError()
                states_item_type_1 = ObservedState.from_dict(data)

                return states_item_type_1

            states_item = _parse_states_item(states_item_data)

            states.append(states_item)

        observed_demonstration = cls(
            objects=objects,
            states=states,
        )

        return observed_demonstration
