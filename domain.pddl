(define (domain costeer)
  (:requirements :strips :typing :negative-preconditions)
  (:types
    t-object - object
    t-manipulator - t-object
    t-surface - t-object
    t-table - t-surface
    t-microwave - t-surface
    t-container - t-object
    t-mug - t-container)
  (:predicates
    (p-free ?x0 - object)
    (p-on ?x0 - object ?x1 - object)
    (p-enclosed ?x0 - object)
    (p-grasped ?x0 - object ?x1 - object))
  (:action a-container-grasp
    :parameters (?sur - t-surface ?cont - t-container ?rob - t-manipulator)
    :precondition (and (p-free ?rob) (p-on ?cont ?sur) (not (p-enclosed ?sur)))
    :effect (and (not (p-on ?cont ?sur)) (p-grasped ?cont ?rob) (not (p-free ?rob))))
  (:action a-microwave-close
    :parameters (?micro - t-microwave ?rob - t-manipulator)
    :precondition (and (p-free ?rob) (not (p-enclosed ?micro)))
    :effect (and (p-free ?rob) (p-enclosed ?micro)))
  (:action a-microwave-open
    :parameters (?micro - t-microwave ?rob - t-manipulator)
    :precondition (and (p-free ?rob) (p-enclosed ?micro))
    :effect (and (p-free ?rob) (not (p-enclosed ?micro))))
  (:action a-microwave-place
    :parameters (?micro - t-microwave ?cont - t-container ?rob - t-manipulator)
    :precondition (and (p-grasped ?cont ?rob) (not (p-enclosed ?micro)))
    :effect (and (p-free ?rob) (p-on ?cont ?micro) (not (p-grasped ?cont ?rob))))
  (:action a-table-place
    :parameters (?table - t-table ?cont - t-container ?rob - t-manipulator)
    :precondition (and (p-grasped ?cont ?rob))
    :effect (and (p-free ?rob) (p-on ?cont ?table) (not (p-grasped ?cont ?rob)))))
