; The same blocks world, the demonstrating person's moves: a hand that shifts a clear block
; onto another in one motion, from the table or from the block it stood on.
(define (domain blocks-person)
  (:requirements :strips :typing :equality)
  (:types block)
  (:predicates (on ?x - block ?y - block)
               (ontable ?x - block)
               (clear ?x - block)
               (handempty)
               (holding ?x - block))

  (:action shift-onto
    :parameters (?x - block ?y - block)
    :precondition (and (clear ?x) (ontable ?x) (clear ?y) (handempty) (not (= ?x ?y)))
    :effect (and (not (ontable ?x)) (not (clear ?y)) (on ?x ?y)))

  (:action shift-over
    :parameters (?x - block ?from - block ?y - block)
    :precondition (and (clear ?x) (on ?x ?from) (clear ?y) (handempty) (not (= ?x ?y)))
    :effect (and (not (on ?x ?from)) (clear ?from) (not (clear ?y)) (on ?x ?y)))

  (:action shift-off
    :parameters (?x - block ?from - block)
    :precondition (and (clear ?x) (on ?x ?from) (handempty))
    :effect (and (not (on ?x ?from)) (clear ?from) (ontable ?x))))
