from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.feature_attribute import FeatureAttribute
    from ..models.learning_config_input_encoding import LearningConfigInputEncoding


T = TypeVar("T", bound="LearningConfigInput")


@_attrs_define
class LearningConfigInput:
    """A learner's hyper-parameters; every field is optional and takes its default when omitted. Every number must be
    finite and within its `minimum`/`maximum` (else 422 `invalid`, naming the field): the bounds keep a learner usable
    (a σ₀, ε or λ₀ of 1e308 was accepted once, and made every exploratory episode fail). The upper bounds of
    `hidden_units`, `max_updates`, `max_derivations` and `node_budget` are this server's limits; `check_every` counts
    towards `max_updates` and `patience` towards `max_derivations`, so they share those limits. Attribute names of
    `vocabulary` must be unique.

        Attributes:
            sigma0 (float | Unset): σ₀: the initial standard deviation of exploration. Default: 15.0.
            gamma (float | Unset): γ: σ is multiplied by γ every `sigma_every` steps. Default: 0.995.
            sigma_every (int | Unset): Training steps between two decays of σ. Default: 100.
            spread_sigma (bool | Unset): Whether each exploratory search draws its own σ uniformly from [0, σ]. Default:
                True.
            observed_weight_spread (float | Unset): λ₀: each exploratory search also scales the distances matched to each
                observed state by its own factor e^(λu), u uniform in [−1, 1); λ decays with σ (λₜ = λ₀·σₜ/σ₀). 0 is the
                report's exploration. Default: 4.0.
            margin (float | Unset): ε: the derivation margin. Default: 8.0.
            hidden_units (int | Unset): Hidden units of the distance network. Default: 20.
            max_updates (int | Unset): u: the most SCG epochs of one retraining. Default: 500.
            check_every (int | Unset): Retraining checks every this many epochs whether it can stop early. Default: 25.
            max_derivations (int | Unset): d: the most derivation rounds of one improvement. Default: 100.
            patience (int | Unset): Derivation rounds without progress before an improvement is given up. Default: 5.
            training_goal (float | Unset): The training error (MSE) at which retraining stops early. Default: 0.0001.
            vocabulary (list[FeatureAttribute] | Unset): The attributes on which the network compares objects (at most
                four), in order; each may list the values the learner expects, which are not needed: values are compared, not
                recognised, so a value nobody declared works as well. Default: colour and texture, with the report's seven
                colours and ten textures.
            input_ (LearningConfigInputEncoding | Unset): What the network's input counts. It compares the objects of the
                two sides attribute by attribute (never by name), and counts the comparisons in bins, each told apart up to
                `cap`.
            trade (bool | Unset): Whether an improvement whose verification stalls may be accepted when the only policies it
                costs earned nothing and lose less reward than it gains. In the service only posted rewards count for it.
                Default: True.
            node_budget (int | Unset): The most nodes one search may expand. Default: 100000.
    """

    sigma0: float | Unset = 15.0
    gamma: float | Unset = 0.995
    sigma_every: int | Unset = 100
    spread_sigma: bool | Unset = True
    observed_weight_spread: float | Unset = 4.0
    margin: float | Unset = 8.0
    hidden_units: int | Unset = 20
    max_updates: int | Unset = 500
    check_every: int | Unset = 25
    max_derivations: int | Unset = 100
    patience: int | Unset = 5
    training_goal: float | Unset = 0.0001
    vocabulary: list[FeatureAttribute] | Unset = UNSET
    input_: LearningConfigInputEncoding | Unset = UNSET
    trade: bool | Unset = True
    node_budget: int | Unset = 100000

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

        vocabulary: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.vocabulary, Unset):
            vocabulary = []
            for vocabulary_item_data in self.vocabulary:
                vocabulary_item = vocabulary_item_data.to_dict()
                vocabulary.append(vocabulary_item)

        input_: dict[str, Any] | Unset = UNSET
        if not isinstance(self.input_, Unset):
            input_ = self.input_.to_dict()

        trade = self.trade

        node_budget = self.node_budget

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if sigma0 is not UNSET:
            field_dict["sigma0"] = sigma0
        if gamma is not UNSET:
            field_dict["gamma"] = gamma
        if sigma_every is not UNSET:
            field_dict["sigma_every"] = sigma_every
        if spread_sigma is not UNSET:
            field_dict["spread_sigma"] = spread_sigma
        if observed_weight_spread is not UNSET:
            field_dict["observed_weight_spread"] = observed_weight_spread
        if margin is not UNSET:
            field_dict["margin"] = margin
        if hidden_units is not UNSET:
            field_dict["hidden_units"] = hidden_units
        if max_updates is not UNSET:
            field_dict["max_updates"] = max_updates
        if check_every is not UNSET:
            field_dict["check_every"] = check_every
        if max_derivations is not UNSET:
            field_dict["max_derivations"] = max_derivations
        if patience is not UNSET:
            field_dict["patience"] = patience
        if training_goal is not UNSET:
            field_dict["training_goal"] = training_goal
        if vocabulary is not UNSET:
            field_dict["vocabulary"] = vocabulary
        if input_ is not UNSET:
            field_dict["input"] = input_
        if trade is not UNSET:
            field_dict["trade"] = trade
        if node_budget is not UNSET:
            field_dict["node_budget"] = node_budget

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.feature_attribute import FeatureAttribute  # noqa: PLC0415
        from ..models.learning_config_input_encoding import LearningConfigInputEncoding  # noqa: PLC0415

        d = dict(src_dict)
        sigma0 = d.pop("sigma0", UNSET)

        gamma = d.pop("gamma", UNSET)

        sigma_every = d.pop("sigma_every", UNSET)

        spread_sigma = d.pop("spread_sigma", UNSET)

        observed_weight_spread = d.pop("observed_weight_spread", UNSET)

        margin = d.pop("margin", UNSET)

        hidden_units = d.pop("hidden_units", UNSET)

        max_updates = d.pop("max_updates", UNSET)

        check_every = d.pop("check_every", UNSET)

        max_derivations = d.pop("max_derivations", UNSET)

        patience = d.pop("patience", UNSET)

        training_goal = d.pop("training_goal", UNSET)

        _vocabulary = d.pop("vocabulary", UNSET)
        vocabulary: list[FeatureAttribute] | Unset = UNSET
        if _vocabulary is not UNSET:
            vocabulary = []
            for vocabulary_item_data in _vocabulary:
                vocabulary_item = FeatureAttribute.from_dict(vocabulary_item_data)

                vocabulary.append(vocabulary_item)

        _input_ = d.pop("input", UNSET)
        input_: LearningConfigInputEncoding | Unset
        if isinstance(_input_, Unset):
            input_ = UNSET
        else:
            input_ = LearningConfigInputEncoding.from_dict(_input_)

        trade = d.pop("trade", UNSET)

        node_budget = d.pop("node_budget", UNSET)

        learning_config_input = cls(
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

        return learning_config_input
