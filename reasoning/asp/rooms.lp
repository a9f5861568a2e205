% The coarse level of the search: the order in which to search the rooms, driven by
% reasoning/rooms.py (docs/ARCHITECTURE.md, "Planning over rooms").
%
% Places:   start (where the robot is) and each room to search; rooms and doors are strings.
% Doors:    door(D,R), door D opens room R onto the hallway. Its state comes from the KB:
%           closed(D) for a door known closed; an open or unknown door is planned as open (a
%           door found closed revises the KB and the caller replans).
% Actions:  move through a door into a room and search it (next/2 and enter/2: the room R
%           follows place A, entered through door D, at travel(A,D,T) then search(R,S) time
%           units); ask a human to open a closed askable/1 door (ask/1, only while the
%           external human_near holds, at question(Q) units). A room no usable door leads
%           into is deferred/1: left to the end, its mass counted as not found before absence.
% External: human_near, while a human is near enough to be asked.
% Masses:   mass(G,R,P), the probability that undecided target G is in room R; out(G,P), that it
%           is in no room to search (absent, or in a room already searched).
%
% Objective (the issue's): the expected time to decide, summed over the undecided targets,
%   sum_R P(R) * E(R) + P(not found) * (E(last) + absence),
% with E(R) the time at which R's search ends. Written as sum over legs of the leg's time times
% the mass still pending when that leg ends, so each weight is a product of inputs and the
% minimisation is linear in the chosen atoms. Times and masses arrive as integers (scaled by
% reasoning/rooms.py: TIME_SCALE and MASS_SCALE), so weights are integers.
%
% Parts, each grounded with typed symbols as parameters (never with program text):
%   room(r, s)            a room to search and its search time;
%   door(d, r), closed(d) a door of room r, and that it is known closed;
%   askable(d)            a closed door a human may be asked to open (not one a human was
%                         already asked to open and did not);
%   travel(a, d, t)       from place a (start or a room) through door d into its room: only
%                         the pairs given can be driven (the caller may keep the nearest);
%   hint(a, r)            r follows a in the first plan tried (a domain heuristic);
%   mass(g, r, p), out(g, p)
%   costs(q, c)           the question's cost and the cost of declaring absence.

#program room(r, s).
room(r).
search(r, s).

#program door(d, r).
door(d, r).

#program closed(d).
closed(d).

#program askable(d).
askable(d).

#program travel(a, d, t).
travel(a, d, t).

#program mass(g, r, p).
mass(g, r, p).

#program out(g, p).
out(g, p).

#program hint(a, r).
hint(a, r).

#program costs(q, c).
question(q).
absence(c).

#program base.
#external human_near.

place(start).
place(R) :- room(R).

{ ask(D) } :- door(D, _), closed(D), askable(D), human_near.
usable(D) :- door(D, _), not closed(D).
usable(D) :- ask(D).
visit(R) :- door(D, R), usable(D).
deferred(R) :- room(R), not visit(R).

% the visited rooms form one path from start: each has one predecessor and is entered through
% one usable door; a place has at most one successor; every visited room is reached
1 { enter(R, D) : door(D, R), usable(D) } 1 :- visit(R).
link(A, R) :- travel(A, D, _), door(D, R).
1 { next(A, R) : link(A, R) } 1 :- visit(R).
:- next(A, _), room(A), not visit(A).
:- place(A), 2 { next(A, R) }.
:- ask(D), not enter(_, D).
reached(start).
reached(R) :- reached(A), next(A, R).
:- visit(R), not reached(R).

% at_or_after(R, Y): room Y is searched at R or after it
at_or_after(R, R) :- visit(R).
at_or_after(R, Y) :- next(R, X), room(R), at_or_after(X, Y).

% the time of the leg into R: travel, the question if its door was asked, the search
leg(R, T + S) :- next(A, R), enter(R, D), travel(A, D, T), search(R, S), not ask(D).
leg(R, T + S + Q) :- next(A, R), enter(R, D), travel(A, D, T), search(R, S), ask(D), question(Q).

% the first plan tried follows the hints (reasoning/rooms.py's greedy order); branch and bound
% improves on it
#heuristic next(A, R) : hint(A, R). [1, true]

m(Y, M) :- room(Y), M = #sum { P, G : mass(G, Y, P) }.
mo(M) :- M = #sum { P, G : out(G, P) }.

% a leg's time is paid by the mass of every room searched at or after it, of the deferred rooms
% and of the target's absence; those and absence also pay the declaration of absence
#minimize { W * M, found, R, Y : leg(R, W), at_or_after(R, Y), m(Y, M) }.
#minimize { W * M, deferred, R, Y : leg(R, W), deferred(Y), m(Y, M) }.
#minimize { W * M, out, R : leg(R, W), mo(M) }.
#minimize { C * M, absence, Y : absence(C), deferred(Y), m(Y, M) }.
#minimize { C * M, absence : absence(C), mo(M) }.

#show next/2.
#show enter/2.
#show ask/1.
#show deferred/1.
