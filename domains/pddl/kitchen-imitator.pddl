; The kitchen of domains/kitchen.json written in PDDL: the imitator's actions.
; It picks an item up, carries it and places it in a container or on a surface.
; Every object stands at a spot: its own, another object's, or the floor's.
(define (domain kitchen-imitator)
  (:requirements :strips :typing :negative-preconditions :existential-preconditions :action-costs)
  (:types item container surface - thing
          thing floor - object)
  (:constants floor - floor)
  (:predicates (at ?a ?b)            ; ?a stands at the spot of ?b
               (agent-at ?a)         ; the agent stands at the spot of ?a
               (held ?a)             ; ?a is in the agent's hand
               (in ?a ?b)            ; item ?a is inside container ?b
               (on ?a ?b))           ; item ?a stands on surface ?b
  (:functions (total-cost) - number)

  (:action move
    :parameters (?target - thing ?spot ?here)
    :precondition (and (at ?target ?spot) (agent-at ?here) (not (agent-at ?spot)))
    :effect (and (not (agent-at ?here)) (agent-at ?spot) (increase (total-cost) 6)))

  (:action pick
    :parameters (?item - item ?spot)
    :precondition (and (not (exists (?any) (held ?any))) (at ?item ?spot) (agent-at ?spot))
    :effect (and (not (at ?item ?spot)) (not (in ?item ?spot)) (not (on ?item ?spot))
                 (held ?item) (increase (total-cost) 4)))

  (:action place-in
    :parameters (?container - container ?item - item ?spot)
    :precondition (and (at ?container ?spot) (agent-at ?spot) (held ?item))
    :effect (and (not (held ?item)) (at ?item ?spot) (in ?item ?container) (increase (total-cost) 5)))

  (:action place-on
    :parameters (?surface - surface ?item - item ?spot)
    :precondition (and (at ?surface ?spot) (agent-at ?spot) (held ?item))
    :effect (and (not (held ?item)) (at ?item ?spot) (on ?item ?surface) (increase (total-cost) 5))))
