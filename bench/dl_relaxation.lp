% A difference-logic relaxation of the two-arm schedule (clingo-dl), for
% bench/refute.py: can every job end by horizon H? Instead of a start atom per job,
% arm and tick (asp/schedule.lp), each job has one integer start s(J), and the
% solver chooses only which arm does each job and in which order two jobs
% that could clash go. Grounding does not grow with the horizon or the
% durations; the pairs grow with the square of the jobs.
%
% It is a relaxation: every valid plan satisfies it, not every answer is a
% plan. A horizon it refutes has no plan; one it allows may still have none.
% What it leaves out: crowding at the tool rack (the tool changes are not
% jobs here, only the setups below), the arm that takes a shared tool having
% to be at the rack and let go of its own first, and R10's end state.
%
% Reads (bench/refute.py builds them from rplanes.ground.tasks.TaskGraph and the bounds):
%   job(J), dur(J,D), allowed(A,J), prec(I,J), carry(T,P), horizon(H),
%   earliest(J,E), tail(J,L)      (rplanes.bounds.compute: valid for every plan)
%   pair(I,J)                     I < J, some arm may do both
%   setup(A,I,J,S)                on arm A, J right after I needs S idle ticks between
%                                 (a move to another place, or a tool change at the rack
%                                 and the moves there and back; these obey the triangle
%                                 inequality, so stating them for every ordered pair is exact)
%   init(A,J,S)                   ticks arm A needs from its start state before J
%   shared(J,K)                   J needs tool K (not a bare tool) on any arm
%   hand(I,J,S)                   ticks between I's end and J's start when K passes
%                                 from I's arm to J's: a move to the rack, release,
%                                 acquire, a move to J
%   near(I,J)                     I < J at one place or on one part (R4, R6)
% Defines:
%   on(A,J)                       arm A does job J
%   first(I,J), firstx(I,J), firstc(I,J)   I goes before J (same arm; a tool passed; crowding)
%   bef(I,J)                      I comes before J on their one arm
%   s(J)                          (difference-logic variable) the start tick of J

% Generate
1 { on(A,J) : allowed(A,J) } 1 :- job(J).
{ first(I,J) } :- pair(I,J).

% Define
both(A,I,J) :- on(A,I), on(A,J), I < J.
bef(I,J) :- both(A,I,J), first(I,J).
bef(J,I) :- both(A,I,J), not first(I,J).

% Test
% windows and the horizon: nothing starts before tick 0
&diff { 0 - s(J) } <= 0 :- job(J).
&diff { 0 - s(J) } <= -E :- earliest(J,E).
&diff { s(J) - 0 } <= H-L :- tail(J,L), horizon(H).
&diff { s(J) - 0 } <= H-D :- dur(J,D), horizon(H).
% precedences (R5, R6, R8)
&diff { s(I) - s(J) } <= -D :- prec(I,J), dur(I,D).
% one arm, one job at a time, with the moves and tool changes between (R1-R3)
&diff { s(I) - s(J) } <= -(D+S) :- both(A,I,J), first(I,J), dur(I,D), setup(A,I,J,S).
&diff { s(J) - s(I) } <= -(D+S) :- both(A,I,J), not first(I,J), dur(J,D), setup(A,J,I,S).
&diff { 0 - s(J) } <= -S :- on(A,J), init(A,J,S).
% R7: the arm that takes a part puts it down and does nothing else in between
:- carry(T,P), on(A,T), not on(A,P).
:- carry(T,P), on(A,T), on(A,X), X != T, X != P, bef(T,X), bef(X,P).
% R2: a shared tool goes from one arm to the other through the rack
cross(I,J) :- on(A,I), on(B,J), A != B, shared(I,K), shared(J,K), I < J.
{ firstx(I,J) } :- cross(I,J).
&diff { s(I) - s(J) } <= -(D+S) :- cross(I,J), firstx(I,J), dur(I,D), hand(I,J,S).
&diff { s(J) - s(I) } <= -(D+S) :- cross(I,J), not firstx(I,J), dur(J,D), hand(J,I,S).
% R4, R6: two arms never act at one place, or on one part, at once
crowd(I,J) :- on(A,I), on(B,J), A != B, near(I,J).
{ firstc(I,J) } :- crowd(I,J).
&diff { s(I) - s(J) } <= -D :- crowd(I,J), firstc(I,J), dur(I,D).
&diff { s(J) - s(I) } <= -D :- crowd(I,J), not firstc(I,J), dur(J,D).

#show on/2.
