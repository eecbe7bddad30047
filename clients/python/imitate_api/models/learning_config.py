from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.feature_attribute import FeatureAttribute
    from ..models.learning_config_encoding import LearningConfigEncoding


T = TypeVar("T", bound="LearningConfig")


@_attrs_define
class LearningConfig:
    """A learner's hyper-parameters, as stored.

    Attributes:
        sigma0 (float): σ₀: the initial standard deviation of exploration.
        gamma (float): γ: σ is multiplied by γ every `sigma_every` steps.
        sigma_every (int): Training steps between two decays of σ.
        spread_sigma (bool): Whether each exploratory search draws its own σ uniformly from [0, σ].
        observed_weight_spread (float): λ₀: each exploratory search also scales the distances matched to each observed
            state by its own factor e^(λu), u uniform in [−1, 1); λ decays with σ (λₜ = λ₀·σₜ/σ₀). 0 is the report's
            exploration.
        margin (float): ε: the derivation margin.
        hidden_units (int): Hidden units of the distance network.
        max_updates (int): u: the most SCG epochs of one retraining.
        check_every (int): Retraining checks every this many epochs whether it can stop early.
        max_derivations (int): d: the most derivation rounds of one improvement.
        patience (int): Derivation rounds without progress before an improvement is given up.
        training_goal (float): The training error (MSE) at which retraining stops early.
        vocabulary (list[FeatureAttribute]): The attributes on which the network compares objects, in order, with the
            values the learner expects.
        input_ (LearningConfigEncoding): What the network's input counts. It compares the objects of the two sides
            attribute by attribute (never by name), and counts the comparisons in bins, each told apart up to `cap`.
        trade (bool): Whether an improvement whose verification stalls may be accepted when the only policies it costs
            earned nothing and lose less reward than it gains. In the service only posted rewards count for it.
        node_budget (int): The most nodes one search may expand.
    """

    sigma0: float
    gamma: float
    sigma_every: int
    spread_sigma: bool
    observed_weight_spread: float
    margin: float
    hidden_units: int
    max_updates: int
    check_every: int
    max_derivations: int
    patience: int
    training_goal: float
    vocabulary: list[FeatureAttribute]
    input_: LearningConfigEncoding
    trade: bool
    node_budget: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        sigma0 = self.sigma0

        gamma = self.gamma

        sigma_every = self.sigma_every

        spread_sigma = self.spread_sigma

        observed_weight_spread = self.observed_weight_spread

        margin = self.margin

        hidden_units = self.hidden_units

        max_updates = self.max_updates

        check_every = self.check_every

        max_derivations = self.max_derivations

        patience = self.patience

        training_goal = self.training_goal

        vocabulary = []
        for vocabulary_item_data in self.vocabulary:
            vocabulary_item = vocabulary_item_data.to_dict()
            vocabulary.append(vocabulary_item)

        input_ = self.input_.to_dict()

        trade = self.trade

        node_budget = self.node_budget

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "sigma0": sigma0,
                "gamma": gamma,
                "sigma_every": sigma_every,
                "spread_sigma": spread_sigma,
                "observed_weight_spread": observed_weight_spread,
                "margin": margin,
                "hidden_units": hidden_units,
                "max_updates": max_updates,
                "check_every": check_every,
                "max_derivations": max_derivations,
                "patience": patience,
                "training_goal": training_goal,
                "vocabulary": vocabulary,
                "input": input_,
                "trade": trade,
                "node_budget": node_budget,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.feature_attribute import FeatureAttribute  # noqa: PLC0415
        from ..models.learning_config_encoding import LearningConfigEncoding  # noqa: PLC0415

        d = dict(src_dict)
        sigma0 = d.pop("sigma0")

        gamma = d.pop("gamma")

        sigma_every = d.pop("sigma_every")

        spread_sigma = d.pop("spread_sigma")

        observed_weight_spread = d.pop("observed_weight_spread")

        margin = d.pop("margin")

        hidden_units = d.pop("hidden_units")

        max_updates = d.pop("max_updates")

        check_every = d.pop("check_every")

        max_derivations = d.pop("max_derivations")

        patience = d.pop("patience")

        training_goal = d.pop("training_goal")

        vocabulary = []
        _vocabulary = d.pop("vocabulary")
        for vocabulary_item_data in _vocabulary:
            vocabulary_item = FeatureAttribute.from_dict(vocabulary_item_data)

            vocabulary.append(vocabulary_item)

        input_ = LearningConfigEncoding.from_dict(d.pop("input"))

        trade = d.pop("trade")

        node_budget = d.pop("node_budget")

        learning_config = cls(
            sigma0=sigma0,
            gamma=gamma,
            sigma_every=sigma_every,
            spread_sigma=spread_sigma,
            observed_weight_spread=observed_weight_spread,
            margin=margin,
            hidden_units=hidden_units,
            max_updates=max_updates,
            check_every=check_every,
            max_derivations=max_derivations,
            patience=patience,
            training_goal=training_goal,
            vocabulary=vocabulary,
            input_=input_,
            trade=trade,
            node_budget=node_budget,
        )

        learning_config.additional_properties = d
        return learning_config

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
