% Objectives below the makespan (domain.md section 6): (2) fewest steps done by
% an arm that is not the part's first choice; (3) fewest primitives, moves and
% tool changes included. The makespan (level 1) is makespan.lp's or the
% horizon's.
%
% Reads:
%   start(A,J,t), rank(A,S,R), move_before(A,t)
% Defines: nothing; only minimize statements.

#program step(t).

% Optimize
#minimize{ 1@2,A,S,t : start(A,S,t), rank(A,S,R), R > 1 }.
#minimize{ 1@1,A,J,t : start(A,J,t) }.
#minimize{ 1@1,A,t,move : move_before(A,t) }.
