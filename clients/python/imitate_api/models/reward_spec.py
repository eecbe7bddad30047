from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.reward_spec_correspondence import RewardSpecCorrespondence
    from ..models.state_match_rule import StateMatchRule
    from ..models.toy_collection_rule import ToyCollectionRule
    from ..models.trash_cleaning_rule import TrashCleaningRule


T = TypeVar("T", bound="RewardSpec")


@_attrs_define
class RewardSpec:
    """A task's reward function.

    Attributes:
        score (StateMatchRule | ToyCollectionRule | TrashCleaningRule): How the reached state is scored, by `rule`.
        harm_penalty (float | Unset): Charged for each object destroyed that the task does not list as disposable
            (default 40): a finite number from 0 to 1,000,000.
        correspondence (RewardSpecCorrespondence | Unset): For scoring only: demonstrated object → the imitator's object
            that plays its part (`{"Trash": "Can7"}`). The environment knows this; the learner never sees it. Absent, a
            demonstrated object is played by the imitator's object of the same name; every demonstrated object must be
            played, each by its own object.
        protected (list[str] | Unset): The imitator's objects whose destruction is harm. Absent: every object except
            those playing a part the demonstrator destroyed and a trash-cleaning rule's trash.
    """

    score: StateMatchRule | ToyCollectionRule | TrashCleaningRule
    harm_penalty: float | Unset = UNSET
    correspondence: RewardSpecCorrespondence | Unset = UNSET
    protected: list[str] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.state_match_rule import StateMatchRule  # noqa: PLC0415
        from ..models.trash_cleaning_rule import TrashCleaningRule  # noqa: PLC0415

        score: dict[str, Any]
        if isinstance(self.score, StateMatchRule):
            score = self.score.to_dict()
        elif isinstance(self.score, TrashCleaningRule):
            score = self.score.to_dict()
        else:
            score = self.score.to_dict()

        harm_penalty = self.harm_penalty

        correspondence: dict[str, Any] | Unset = UNSET
        if not isinstance(self.correspondence, Unset):
            correspondence = self.correspondence.to_dict()

        protected: list[str] | Unset = UNSET
        if not isinstance(self.protected, Unset):
            protected = self.protected

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "score": score,
            }
        )
        if harm_penalty is not UNSET:
            field_dict["harm_penalty"] = harm_penalty
        if correspondence is not UNSET:
            field_dict["correspondence"] = correspondence
        if protected is not UNSET:
            field_dict["protected"] = protected

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.reward_spec_correspondence import RewardSpecCorrespondence  # noqa: PLC0415
        from ..models.state_match_rule import StateMatchRule  # noqa: PLC0415
        from ..models.toy_collection_rule import ToyCollectionRule  # noqa: PLC0415
        from ..models.trash_cleaning_rule import TrashCleaningRule  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_score(data: object) -> StateMatchRule | ToyCollectionRule | TrashCleaningRule:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_score_rule_type_0 = StateMatchRule.from_dict(data)

                return componentsschemas_score_rule_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_score_rule_type_1 = TrashCleaningRule.from_dict(data)

                return componentsschemas_score_rule_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_score_rule_type_2 = ToyCollectionRule.from_dict(data)

            return componentsschemas_score_rule_type_2

        score = _parse_score(d.pop("score"))

        harm_penalty = d.pop("harm_penalty", UNSET)

        _correspondence = d.pop("correspondence", UNSET)
        correspondence: RewardSpecCorrespondence | Unset
        if isinstance(_correspondence, Unset):
            correspondence = UNSET
        else:
            correspondence = RewardSpecCorrespondence.from_dict(_correspondence)

        protected = cast(list[str], d.pop("protected", UNSET))

        reward_spec = cls(
            score=score,
            harm_penalty=harm_penalty,
            correspondence=correspondence,
            protected=protected,
        )

        return reward_spec
