; The kitchen of domains/kitchen.json written in PDDL: the demonstrator's actions.
; It does what the imitator does, and it can also slide an item standing on a surface
; along the counter into a container or onto another surface, going along with it.
; Every object stands at a spot: its own, another object's, or the floor's.
(define (domain kitchen-demonstrator)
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
    :effect (and (not (held ?item)) (at ?item ?spot) (on ?item ?surface) (increase (total-cost) 5)))

  (:action slide-into
    :parameters (?item - item ?container - container ?from ?spot ?there)
    :precondition (and (not (exists (?any) (held ?any)))
                       (on ?item ?from) (at ?item ?spot) (agent-at ?spot)
                       (at ?container ?there) (not (agent-at ?there)))
    :effect (and (not (on ?item ?from)) (not (at ?item ?spot)) (at ?item ?there) (in ?item ?container)
                 (not (agent-at ?spot)) (agent-at ?there) (increase (total-cost) 7)))

  (:action slide-onto
    :parameters (?item - item ?surface - surface ?from ?spot ?there)
    :precondition (and (not (exists (?any) (held ?any)))
                       (on ?item ?from) (at ?item ?spot) (agent-at ?spot)
                       (at ?surface ?there) (not (agent-at ?there)))
    :effect (and (not (on ?item ?from)) (not (at ?item ?spot)) (at ?item ?there) (on ?item ?surface)
                 (not (agent-at ?spot)) (agent-at ?there) (increase (total-cost) 7))))
