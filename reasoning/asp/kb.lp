% The knowledge base of Zhang & Sridharan, "Combining Answer Set Programming and POMDPs for
% Knowledge Representation and Reasoning on Mobile Robots", section 3.1 (DESIGN 5), written for
% multi-shot solving driven by reasoning/kb.py.
%
% Sorts:    room/1, object/1, class/1, step/1 (steps count from 1, as the paper's step(1..end)).
% Statics:  is(O,C) (object O is of primary class C), subclass(C1,C2) (C1 is a child of C2).
% Fluents:  in(O,R), exists(C,R), accessible(R), inside holds(F,I) and -holds(F,I).
%
% Parts, each grounded with typed symbols as parameters (never with program text):
%   room(r), class(c), object(o,c), subclass(c1,c2)   one static fact each;
%   fact_in(o,r,t), fact_not_in, fact_exists, ...     the external of one told fact, grounded
%                                                     with its step;
%   tellable_object(o), tellable_class(c)             from the next grounded step on, facts
%                                                     about o (in/2) or c (exists/2) can be told
%                                                     at a step already ground;
%   step(t)                                            the told-fact externals and rules of step t;
%   rolling_carry(t), rolling_carry_told(t)           the atoms inertia reads at step t, as
%                                                     externals (the rolling program).
% User rule files are loaded into the same program: their base part is grounded with the
% statics, and a `#program step(t).` part in them is grounded with every new step.
%
% Told facts (sensor, human, initial knowledge, journal) enter as the externals told_in/3,
% told_exists/3, told_accessible/2 and their told_not_* twins. reasoning/kb.py sets a told
% external free and assumes it true at every solve, so contradicting told facts come back as an
% unsatisfiable core (a conflict); retracting a fact sets its external false. Neither a new
% step nor a retraction re-grounds what is already ground.
%
% Inertia (the choices DESIGN 5 leaves open; reasoning/kb.py's docstring says why):
%   in         both ways (a derived negative follows its reason, a told one persists). Rule
%              (4) is read as "unless known to be elsewhere" (not -holds): the paper's
%              "not holds(in(O,R2),I+1), R1 != R2" holds for *some* other room as soon as
%              there are three rooms, and would keep the old room next to the new one.
%   accessible both ways.
%   exists     negatives persist ("looked and saw none" stays true until an instance is placed
%              there); a positive persists only when it was told (`observed`), not when derived
%              from in/2, so moving the last known printer out of the lab at step I also removes
%              holds(exists(printer,lab),I), as in the paper's example.
% Internal atoms (told_*/2,3, observed/2, observed_not/2, tellable_*/1) are left out of the
% KB's answer sets.
%

#program room(r).
room(r).

#program class(c).
class(c).

#program object(o, c).
object(o).
is(o, c).

#program subclass(c1, c2).
subclass(c1, c2).

% One told fact, when it is known before its step is ground (initial knowledge, a fact at a new
% step): its external alone, grounded with the step.
#program fact_in(o, r, t).
#external told_in(o, r, t).

#program fact_not_in(o, r, t).
#external told_not_in(o, r, t).

#program fact_exists(c, r, t).
#external told_exists(c, r, t).

#program fact_not_exists(c, r, t).
#external told_not_exists(c, r, t).

#program fact_accessible(r, t).
#external told_accessible(r, t).

#program fact_not_accessible(r, t).
#external told_not_accessible(r, t).

% A window's start (reasoning/kbprogram.py, PerStepProgram.build): the atoms of the step before it
% that inertia looks back at, one fact each; the steps before are not ground.
#program carry_holds(f, t).
holds(f, t).

#program carry_not_holds(f, t).
-holds(f, t).

#program carry_observed(f, t).
observed(f, t).

#program carry_observed_not(f, t).
observed_not(f, t).

% The rolling program (reasoning/kbrolling.py, RollingProgram): one step ground once, with the
% atoms of the step before it that inertia looks back at as externals, set from the last answer
% set at each new step instead of grounding one. rolling_carry(t): locations and doors, all a
% history of located objects and doors carries; rolling_carry_told(t): what told absences,
% presences and "not here" facts leave.
#program rolling_carry(t).
#external holds(in(O,R), t) : object(O), room(R).
#external holds(accessible(R), t) : room(R).
#external -holds(accessible(R), t) : room(R).

#program rolling_carry_told(t).
#external -holds(exists(C,R), t) : class(C), room(R).
#external observed(exists(C,R), t) : class(C), room(R).
#external observed_not(in(O,R), t) : object(O), room(R).

#program tellable_object(o).
tellable_object(o).

#program tellable_class(c).
tellable_class(c).

#program step(t).
step(t).

#external told_in(O,R,t) : tellable_object(O), room(R).
#external told_not_in(O,R,t) : tellable_object(O), room(R).
#external told_exists(C,R,t) : tellable_class(C), room(R).
#external told_not_exists(C,R,t) : tellable_class(C), room(R).
#external told_accessible(R,t) : room(R).
#external told_not_accessible(R,t) : room(R).

holds(in(O,R), t) :- told_in(O,R,t).
holds(exists(C,R), t) :- told_exists(C,R,t).
-holds(exists(C,R), t) :- told_not_exists(C,R,t).
holds(accessible(R), t) :- room(R), told_accessible(R,t).
-holds(accessible(R), t) :- room(R), told_not_accessible(R,t).

% (1) an object of class C in room R means an instance of C exists in R.
holds(exists(C,R), t) :- is(O,C), room(R), holds(in(O,R), t).
% (2) ... and so does an instance of every superclass of C.
holds(exists(C1,R), t) :- subclass(C2,C1), room(R), holds(exists(C2,R), t).
% (3) an object is in one room at a time.
-holds(in(O,R2), t) :- object(O), room(R1), room(R2), R1 != R2, holds(in(O,R1), t).

% Contrapositives of (1) and (2): no instance of C in R means none of its subclasses and no
% object of class C there. This is what lets "looked and saw none" override inertia of in/2.
-holds(exists(C2,R), t) :- subclass(C2,C1), room(R), -holds(exists(C1,R), t).
-holds(in(O,R), t) :- is(O,C), room(R), -holds(exists(C,R), t).

% (4) inertia of in/2, both ways. A derived -holds(in(O,R),I) follows its reason (rule (3)
% from where O is, or a negative exists/2, which persist themselves); a told one persists
% through observed_not/2 until O is placed in R. Carrying every -holds(in) forward instead
% would double the ground program of every step.
holds(in(O,R), t) :- object(O), room(R), holds(in(O,R), t-1), not -holds(in(O,R), t).
observed_not(in(O,R), t) :- told_not_in(O,R,t).
observed_not(in(O,R), t) :-
    object(O), room(R), observed_not(in(O,R), t-1), not holds(in(O,R), t).
-holds(in(O,R), t) :- object(O), room(R), observed_not(in(O,R), t).

% Inertia of accessible/1, both ways.
holds(accessible(R), t) :- room(R), holds(accessible(R), t-1), not -holds(accessible(R), t).
-holds(accessible(R), t) :- room(R), -holds(accessible(R), t-1), not holds(accessible(R), t).

% Inertia of exists/2: told positives, and all negatives.
observed(exists(C,R), t) :- told_exists(C,R,t).
observed(exists(C,R), t) :-
    class(C), room(R), observed(exists(C,R), t-1), not -holds(exists(C,R), t).
holds(exists(C,R), t) :- class(C), room(R), observed(exists(C,R), t).
-holds(exists(C,R), t) :-
    class(C), room(R), -holds(exists(C,R), t-1), not holds(exists(C,R), t).

% No #show lines, on purpose: a #show would hide the atoms of user rule files, and clasp computes
% the cautious consequences the KB reads (atoms true in every answer set) over shown atoms only.
% reasoning/kb.py shows every atom but the internal ones listed in the opening comment.
